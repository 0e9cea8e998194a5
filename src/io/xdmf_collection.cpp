/// Reading and writing the temporal collection of a frame series (xdmf_collection.hpp).
#include "io/xdmf_collection.hpp"

#include <fmt/format.h>

#include <cstdlib>

#include "core/error.hpp"
#include "io/output_files.hpp"
#include "io/xdmf_text.hpp"

namespace tumble::io::xdmf {

namespace fs = std::filesystem;

std::vector<FrameGrid> read_frame_grids(const fs::path& path, std::string_view name) {
  std::vector<FrameGrid> out;
  std::error_code ec;
  if (!fs::exists(path, ec)) return out;
  const std::string text = read_file_to_resume(path);
  const std::string open = fmt::format("      <Grid Name=\"{}_", name);
  const std::string close = "      </Grid>\n";
  const std::string time_key = "<Time Value=\"";
  for (std::size_t pos = text.find(open); pos != std::string::npos; pos = text.find(open, pos)) {
    const std::size_t end = text.find(close, pos);
    const std::size_t tk = text.find(time_key, pos);
    if (end == std::string::npos || tk == std::string::npos || tk > end)
      throw core::Error(fmt::format("cannot resume '{}': a frame without time", path.string()));
    const char* number = text.c_str() + pos + open.size();
    char* stop = nullptr;
    const unsigned long frame = std::strtoul(number, &stop, 10);
    if (stop == number)
      throw core::Error(fmt::format("cannot resume '{}': a frame without number", path.string()));
    out.push_back({frame, std::strtod(text.c_str() + tk + time_key.size(), nullptr),
                   text.substr(pos, end + close.size() - pos)});
    pos = end + close.size();
  }
  return out;
}

std::string temporal_collection(std::string_view name, const std::vector<std::string>& grids,
                                std::string_view extra) {
  std::string body = fmt::format(
      "    <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n", name);
  for (const std::string& g : grids) body += g;
  body += extra;
  body += "    </Grid>\n";
  return document(body);
}

}  // namespace tumble::io::xdmf
