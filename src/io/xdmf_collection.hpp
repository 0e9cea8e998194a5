/// The temporal collection of an XDMF frame series (<name>.xdmf beside frames/<name>_NNNNNN.h5),
/// shared by the fluid and the particle frame writers: reading back the frame grids of an
/// existing file (to resume a run) and writing the whole document. The grid text is the one
/// the writers produce: "      <Grid Name=\"<name>_<frame>\" ..." up to "      </Grid>\n", with a
/// "<Time Value=\"...\"" inside. No equations.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace tumble::io::xdmf {

/// One frame grid of a collection: its number, its time and its text (opening to closing line).
struct FrameGrid {
  std::size_t frame = 0;
  double time = 0;
  std::string text;
};

/// The frame grids of collection `name` in the XDMF file `path`, in file order; empty if the
/// file does not exist. Throws core::Error("cannot resume '<path>': ...") when the file cannot
/// be read or a grid lacks its number or its time.
std::vector<FrameGrid> read_frame_grids(const std::filesystem::path& path, std::string_view name);

/// The XDMF document of the temporal collection `name` holding `grids` and then `extra`.
std::string temporal_collection(std::string_view name, const std::vector<std::string>& grids,
                                std::string_view extra = {});

}  // namespace tumble::io::xdmf
