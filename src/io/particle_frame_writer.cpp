/// ParticleFrameWriter implementation (see particle_frame_writer.hpp).
#include "io/particle_frame_writer.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <sstream>
#include <type_traits>

#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_files.hpp"
#include "io/xdmf_collection.hpp"
#include "io/xdmf_text.hpp"

namespace tumble::io {

namespace fs = std::filesystem;

// Vec3 arrays are written as (N, 3) doubles straight from the vector's storage.
static_assert(sizeof(core::Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<core::Vec3>);
static_assert(sizeof(int) == sizeof(std::int32_t));

namespace {

const double* doubles(const std::vector<core::Vec3>& v) {
  return v.empty() ? nullptr : &v.front().x;
}

void check_sizes(const dem::ParticleSet& p) {
  const std::size_t n = p.size();
  if (p.material.size() != n || p.radius.size() != n || p.position.size() != n ||
      p.velocity.size() != n || p.omega.size() != n || p.force.size() != n ||
      p.contacts.size() != n) {
    throw core::Error("particle frame output: ParticleSet arrays have different lengths");
  }
}

}  // namespace

ParticleFrameWriter::ParticleFrameWriter(fs::path directory, std::string name)
    : directory_(std::move(directory)), name_(std::move(name)) {
  if (name_.empty() || name_.find('/') != std::string::npos) {
    throw core::Error(fmt::format("particle frame output: invalid name '{}'", name_));
  }
  create_output_directory(directory_ / "frames");
}

ParticleFrameWriter::ParticleFrameWriter(fs::path directory, std::string name, ResumeAt at,
                                         std::size_t next_frame)
    : ParticleFrameWriter(std::move(directory), std::move(name)) {
  next_frame_ = next_frame;
  const fs::path xdmf = xdmf_path();
  std::error_code ec;
  if (fs::exists(xdmf, ec)) {
    for (xdmf::FrameGrid& g : xdmf::read_frame_grids(xdmf, name_))
      if (g.frame < next_frame && g.time <= at.time) grids_.push_back(std::move(g.text));
    write_text_file_atomic(xdmf, xdmf::temporal_collection(name_, grids_));
  }
  // Frame files of the dropped frames (a killed run may have written past its checkpoint).
  remove_frame_files_from(directory_ / "frames", name_ + "_", next_frame);
}

fs::path ParticleFrameWriter::xdmf_path() const { return directory_ / (name_ + ".xdmf"); }

std::string ParticleFrameWriter::frame_file_name(std::size_t frame) const {
  return fmt::format("frames/{}_{:06d}.h5", name_, frame);
}

fs::path ParticleFrameWriter::frame_path(std::size_t frame) const {
  return directory_ / frame_file_name(frame);
}

std::size_t ParticleFrameWriter::write(double time, const dem::ParticleSet& p) {
  check_sizes(p);
  const std::size_t frame = next_frame_;
  const std::size_t n = p.size();
  const hsize_t hn = n;
  const std::string rel = frame_file_name(frame);
  const fs::path path = directory_ / rel;

  // 1. Heavy data: one self-contained file, closed and on disk before anything refers to it.
  {
    std::vector<std::int64_t> connectivity(n);
    std::iota(connectivity.begin(), connectivity.end(), std::int64_t{0});
    h5::File file = h5::create_file(path);
    const hid_t f = file.get();
    h5::write_attribute(f, "time", time);
    h5::write_attribute(f, "frame", static_cast<std::int64_t>(frame));
    h5::write_attribute(f, "count", static_cast<std::int64_t>(n));
    h5::write_dataset(f, "connectivity", connectivity.data(), {hn});
    h5::write_dataset(f, "position", doubles(p.position), {hn, 3});
    h5::write_dataset(f, "radius", p.radius.data(), {hn});
    h5::write_dataset(f, "id", p.id.data(), {hn});
    h5::write_dataset(f, "material", p.material.data(), {hn});
    h5::write_dataset(f, "velocity", doubles(p.velocity), {hn, 3});
    h5::write_dataset(f, "omega", doubles(p.omega), {hn, 3});
    h5::write_dataset(f, "force", doubles(p.force), {hn, 3});
    h5::write_dataset(f, "contacts", p.contacts.data(), {hn});
    file.close(fmt::format("cannot close '{}'", path.string()));
  }
  sync_path(path);

  // 2. Light data: this frame's grid, then the whole collection replaced atomically.
  using xdmf::Center;
  using xdmf::Number;
  constexpr int in = 8;  // indentation of the grid's children
  std::string g =
      fmt::format("      <Grid Name=\"{}_{:06d}\" GridType=\"Uniform\">\n", name_, frame);
  g += fmt::format("{:{}}<Time Value=\"{}\"/>\n", "", in, format_exact(time));
  g += fmt::format(
      "{:{}}<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
      "NodesPerElement=\"1\">\n",
      "", in, n);
  g += xdmf::hdf_item(rel, "/connectivity", Number::int64, {n}, in + 2);
  g += fmt::format("{:{}}</Topology>\n", "", in);
  g += fmt::format("{:{}}<Geometry GeometryType=\"XYZ\">\n", "", in);
  g += xdmf::hdf_item(rel, "/position", Number::float64, {n, 3}, in + 2);
  g += fmt::format("{:{}}</Geometry>\n", "", in);
  g += xdmf::attribute("radius", false, Center::node, rel, "/radius", Number::float64, n, in);
  g += xdmf::attribute("id", false, Center::node, rel, "/id", Number::int64, n, in);
  g += xdmf::attribute("material", false, Center::node, rel, "/material", Number::int32, n, in);
  g += xdmf::attribute("velocity", true, Center::node, rel, "/velocity", Number::float64, n, in);
  g += xdmf::attribute("omega", true, Center::node, rel, "/omega", Number::float64, n, in);
  g += xdmf::attribute("force", true, Center::node, rel, "/force", Number::float64, n, in);
  g += xdmf::attribute("contacts", false, Center::node, rel, "/contacts", Number::int32, n, in);
  g += "      </Grid>\n";

  write_text_file_atomic(xdmf_path(), xdmf::temporal_collection(name_, grids_, g));
  grids_.push_back(std::move(g));  // only after the file is in place (strong guarantee)
  ++next_frame_;
  return frame;
}

}  // namespace tumble::io
