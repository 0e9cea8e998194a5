/// Checkpoints of a fluid-only run (see fluid_run_checkpoint.hpp).
#include "io/fluid_run_checkpoint.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_files.hpp"

namespace tumble::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "tumble-fluid-run-checkpoint";
constexpr const char* kDemFormat = "tumble-checkpoint";  // checkpoint_file.cpp

void write_file(const fs::path& path, const FluidRunCheckpoint& c) {
  h5::File file = h5::create_file(path);
  const hid_t f = file.get();
  h5::write_attribute(f, "format", std::string(kFormat));
  h5::write_attribute(f, "version", kFluidRunCheckpointVersion);
  h5::write_attribute(f, "case_name", c.case_name);
  h5::write_attribute(f, "index", c.index);
  h5::write_attribute(f, "time", c.fluid.time);
  h5::write_attribute(f, "steps", c.fluid.steps);
  {
    h5::Group g = h5::create_group(f, "fluid");
    write_fluid_state(g.get(), c.fluid);
  }
  {
    h5::Group g = h5::create_group(f, "time_stepping");
    write_fluid_stepping(g.get(), c.stepping);
  }
  {
    h5::Group g = h5::create_group(f, "output");
    h5::write_attribute(g.get(), "next_frame", c.output.next_frame);
    h5::write_attribute(g.get(), "next_series", c.output.next_series);
    h5::write_attribute(g.get(), "next_checkpoint", c.output.next_checkpoint);
    h5::write_attribute(g.get(), "frame_count", c.output.frame_count);
  }
  file.close(fmt::format("cannot close '{}'", path.string()));
}

std::int64_t non_negative(hid_t loc, const char* name) {
  const std::int64_t v = h5::read_attribute_int64(loc, name);
  if (v < 0) throw core::Error(fmt::format("attribute '{}' is negative ({})", name, v));
  return v;
}

FluidRunCheckpoint read_file(const fs::path& path) {
  h5::File file = h5::open_file_read(path);
  const hid_t f = file.get();
  const std::string format =
      H5Aexists(f, "format") > 0 ? h5::read_attribute_string(f, "format") : std::string();
  if (format == kDemFormat)
    throw core::InputError(path.string(), 0, "",
                           h5::has_member(f, "fluid")
                               ? "this is the checkpoint of a coupled (fluid-particle) run; the "
                                 "case is a fluid-only case"
                               : "this is the checkpoint of a DEM run; the case is a fluid-only "
                                 "case");
  if (format != kFormat)
    throw core::Error(fmt::format("not a checkpoint of a fluid run (no attribute format = '{}')",
                                  kFormat));
  if (const std::int64_t v = h5::read_attribute_int64(f, "version");
      v != kFluidRunCheckpointVersion)
    throw core::Error(fmt::format("fluid-run checkpoint format version {}, this tumble reads {}",
                                  v, kFluidRunCheckpointVersion));
  FluidRunCheckpoint c;
  c.case_name = h5::read_attribute_string(f, "case_name");
  c.index = non_negative(f, "index");
  c.fluid = read_fluid_state(h5::open_group(f, "fluid").get());
  {
    c.stepping = read_fluid_stepping(h5::open_group(f, "time_stepping").get());
  }
  {
    h5::Group g = h5::open_group(f, "output");
    c.output.next_frame = non_negative(g.get(), "next_frame");
    c.output.next_series = non_negative(g.get(), "next_series");
    c.output.next_checkpoint = non_negative(g.get(), "next_checkpoint");
    c.output.frame_count = non_negative(g.get(), "frame_count");
  }
  return c;
}

}  // namespace

void write_fluid_run_checkpoint(const fs::path& path, const FluidRunCheckpoint& c) {
  write_file_atomic(path, [&](const fs::path& tmp) { write_file(tmp, c); });
}

FluidRunCheckpoint read_fluid_run_checkpoint(const fs::path& path) {
  return read_checkpoint_with(path, [](const fs::path& p) { return read_file(p); });
}

FluidRunCheckpointWriter::FluidRunCheckpointWriter(fs::path directory)
    : directory_(std::move(directory)), names_(directory_) {}

fs::path FluidRunCheckpointWriter::write(const FluidRunCheckpoint& c) {
  const fs::path file = path(c.index);
  create_output_directory(file.parent_path());
  write_fluid_run_checkpoint(file, c);
  replace_with_link(file, latest_path());  // checkpoint_latest.h5, as CheckpointWriter
  return file;
}

}  // namespace tumble::io
