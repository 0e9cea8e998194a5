/// Output-folder helpers (see output_files.hpp).
#include "io/output_files.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.hpp"

namespace tumble::io {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail_errno(const std::string& what, const fs::path& path, int err) {
  throw core::Error(fmt::format("{} '{}': {}", what, path.string(), std::strerror(err)));
}

/// Closes a POSIX descriptor on scope exit unless released.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  /// Closes now and reports the error of close(2) (0 on success).
  int close_now() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

}  // namespace

void create_output_directory(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw core::Error(fmt::format("output folder '{}' exists and is not a folder", dir.string()));
    }
    return;
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw core::Error(fmt::format("cannot create output folder '{}': {}", dir.string(),
                                  ec ? ec.message() : std::string("unknown error")));
  }
}

void sync_path(const fs::path& path) {
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) fail_errno("cannot open for fsync", path, errno);
  if (::fsync(fd.get()) != 0) fail_errno("fsync failed for", path, errno);
}

void replace_with_link(const fs::path& target, const fs::path& name) {
  fs::path tmp = name;
  tmp += ".tmp";
  std::error_code ec;
  fs::remove(tmp, ec);
  if (::link(target.c_str(), tmp.c_str()) != 0) {
    fs::copy_file(target, tmp, fs::copy_options::overwrite_existing, ec);
    if (ec)
      throw core::Error(
          fmt::format("cannot copy '{}' to '{}': {}", target.string(), tmp.string(), ec.message()));
    sync_path(tmp);
  }
  if (::rename(tmp.c_str(), name.c_str()) != 0) {
    const int err = errno;
    fs::remove(tmp, ec);
    fail_errno("cannot rename onto", name, err);
  }
  sync_path(name.has_parent_path() ? name.parent_path() : fs::path("."));
}

std::string read_file_to_resume(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream all;
  all << in.rdbuf();
  if (!in) throw core::Error(fmt::format("cannot read '{}' to resume it", path.string()));
  return all.str();
}

void write_text_file_atomic(const fs::path& path, std::string_view text) {
  // A name unique per process and call, in the same folder (rename must not cross devices).
  static std::atomic<unsigned> counter{0};
  fs::path tmp = path;
  tmp += fmt::format(".tmp.{}.{}", static_cast<long>(::getpid()), counter++);

  Fd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (fd.get() < 0) fail_errno("cannot create", tmp, errno);
  auto remove_tmp = [&] {
    std::error_code ec;
    fs::remove(tmp, ec);
  };
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd.get(), p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      remove_tmp();
      fail_errno("cannot write", tmp, err);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd.get()) != 0) {
    const int err = errno;
    remove_tmp();
    fail_errno("fsync failed for", tmp, err);
  }
  if (const int err = fd.close_now(); err != 0) {
    remove_tmp();
    fail_errno("cannot close", tmp, err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    remove_tmp();
    fail_errno("cannot rename temporary file onto", path, err);
  }
  // Make the rename itself durable.
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  sync_path(folder);
}

std::string format_exact(double value) { return fmt::format("{:.17g}", value); }

void write_file_atomic(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  fs::path tmp = path;
  tmp += ".tmp";
  try {
    write(tmp);
    sync_path(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::error_code ec;
    fs::remove(tmp, ec);
    fail_errno("cannot rename the temporary file onto", path, err);
  }
  sync_path(path.has_parent_path() ? path.parent_path() : fs::path("."));
}

void remove_frame_files_from(const fs::path& frames_dir, const std::string& prefix,
                             std::size_t first) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(frames_dir, ec)) {
    const std::string file = entry.path().filename().string();
    if (file.size() <= prefix.size() + 3 || file.compare(0, prefix.size(), prefix) != 0 ||
        file.compare(file.size() - 3, 3, ".h5") != 0)
      continue;
    const std::string digits = file.substr(prefix.size(), file.size() - prefix.size() - 3);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    if (std::strtoull(digits.c_str(), nullptr, 10) >= first) stale.push_back(entry.path());
  }
  for (const fs::path& f : stale) fs::remove(f, ec);
}

}  // namespace tumble::io
