/// Output-folder helpers: creating the run's output directory and writing small text files
/// (effective configuration, XDMF index files) atomically, so that a reader or a run killed at
/// any moment sees either the previous complete file or the new complete file, never a torn
/// one. Atomicity: write a temporary file in the same folder, fsync it, rename(2) it over the
/// target (atomic on POSIX file systems), then fsync the folder so the rename is durable.
/// No equations; reference: POSIX rename(2), fsync(2).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace tumble::io {

/// Creates `dir` and its missing parents. Throws core::Error when `dir` exists and is not a
/// folder, or cannot be created.
void create_output_directory(const std::filesystem::path& dir);

/// Replaces the contents of `path` by `text` atomically (temp file + fsync + rename + fsync of
/// the folder). The folder must exist. Throws core::Error naming the path on any failure; the
/// previous contents of `path`, if any, are then left untouched.
void write_text_file_atomic(const std::filesystem::path& path, std::string_view text);

/// The whole text of an output file that a restart resumes; core::Error("cannot read '<path>'
/// to resume it") when it cannot be read.
std::string read_file_to_resume(const std::filesystem::path& path);

/// Replaces `path` atomically by a file that `write` creates at the temporary path it is given
/// (path + ".tmp"; e.g. an HDF5 file, closed before write returns): the temporary file is
/// fsync'ed and renamed onto `path`, then the folder is fsync'ed. If `write` throws, the
/// temporary file is removed and the exception propagates; `path` keeps its previous contents.
void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(const std::filesystem::path& tmp)>& write);

/// Deletes the frame files `<frames_dir>/<prefix>NNNNNN.h5` numbered `first` and above (frames
/// past a restart point); other files are left alone, a missing folder is not an error.
void remove_frame_files_from(const std::filesystem::path& frames_dir, const std::string& prefix,
                             std::size_t first);

/// fsync(2) of an existing file or folder (so that data already closed is on disk).
/// Throws core::Error on failure.
void sync_path(const std::filesystem::path& path);

/// Makes `name` refer to the complete file `target` (checkpoint_latest.h5): a new hard link
/// (or a copy where links are not possible) under a temporary name, renamed over `name`, then
/// an fsync of the folder, so that `name` always refers to a complete file, even if the
/// process is killed meanwhile. Throws core::Error on failure.
void replace_with_link(const std::filesystem::path& target, const std::filesystem::path& name);

/// Formats a double so that it reads back to the same value ("{:.17g}").
std::string format_exact(double value);

}  // namespace tumble::io
