/// FluidSeries and FluidFrames (fluid_output_files.hpp).
#include "app/fluid_output_files.hpp"

#include <fmt/format.h>

#include <array>

#include "io/fluid_fields.hpp"
#include "io/output_files.hpp"

namespace tumble::app {

namespace fs = std::filesystem;

FluidSeries::FluidSeries(const fs::path& path, const FluidCase& c,
                         const std::optional<io::ResumeAt>& resume)
    : case_(c) {
  const std::string head = header();
  const long kept = resume ? io::resume_csv(path, head, *resume) : -1;
  if (kept >= 0) {
    rows_ = static_cast<std::size_t>(kept);
    file_ = std::make_unique<io::CsvFile>(path, io::CsvFile::Mode::append);
  } else {
    file_ = std::make_unique<io::CsvFile>(path);
    file_->write_line(head);
  }
}

void FluidSeries::write(const fluid::NavierStokes& ns, const fluid::PressureProbes* probes,
                        const StepFigures& s) {
  std::vector<double> v{ns.time(), s.dt, ns.kinetic_energy()};
  for (const FluidForceOutput& f : case_.forces) {
    const fluid::WallForce w = fluid::wall_force(ns, f.part);
    for (const core::Vec3* x : {&w.volume, &w.surface}) v.insert(v.end(), {x->x, x->y, x->z});
    if (f.coefficient_scale) {
      const double k = *f.coefficient_scale;
      for (const core::Vec3* x : {&w.volume, &w.surface})
        v.insert(v.end(), {k * x->x, k * x->y, k * x->z});
    }
  }
  if (probes)
    for (const double p : probes->values(ns)) v.push_back(p);
  v.insert(v.end(), {static_cast<double>(s.nonlinear), static_cast<double>(s.momentum),
                     static_cast<double>(s.pressure), s.pressure_residual, s.divergence,
                     s.velocity_change, s.ok ? 1.0 : 0.0});
  std::string line;
  for (const double x : v) {
    if (!line.empty()) line += ',';  // appended piecewise (GCC 12 -Wrestrict false positive)
    line += io::format_exact(x);
  }
  file_->write_line(line);
  ++rows_;
}

std::string FluidSeries::header() const {
  std::vector<std::string> cols{"time", "dt", "kinetic_energy"};
  for (const FluidForceOutput& f : case_.forces) {
    for (const char* method : {"volume", "surface"})
      for (const char* comp : {"x", "y", "z"})
        cols.push_back(fmt::format("{}_f{}_{}", f.name, comp, method));
    if (f.coefficient_scale)
      for (const char* method : {"volume", "surface"})
        for (const char* comp : {"x", "y", "z"})
          cols.push_back(fmt::format("{}_c{}_{}", f.name, comp, method));
  }
  for (const std::string& p : case_.probe_names) cols.push_back("p_" + p);
  for (const char* s : {"nonlinear_iterations", "momentum_iterations", "pressure_iterations",
                        "pressure_residual", "max_divergence", "velocity_change", "converged"})
    cols.emplace_back(s);
  std::string out;
  for (const std::string& col : cols) {
    if (!out.empty()) out += ',';
    out += col;
  }
  return out;
}

namespace {

io::FluidFrameWriter make_writer(const fs::path& dir, const mesh::MeshLevel& m,
                                 const std::optional<io::ResumeAt>& resume,
                                 std::int64_t next_frame) {
  if (!resume) return io::FluidFrameWriter(dir, m, "fluid");
  return io::FluidFrameWriter(dir, m, "fluid", *resume, static_cast<std::size_t>(next_frame));
}

}  // namespace

FluidFrames::FluidFrames(const fs::path& dir, const mesh::MeshLevel& m,
                         const fluid::FluidSetup& setup, const std::optional<io::ResumeAt>& resume,
                         std::int64_t next_frame)
    : mesh_(m), writer_(make_writer(dir, m, resume, next_frame)) {
  std::vector<mesh::Index> parts;
  for (mesh::Index id = 0; id < static_cast<mesh::Index>(m.boundary_parts.size()); ++id) {
    bool out = false;
    for (const fluid::VelocityBoundary& b : setup.boundaries)
      out = out || (b.part == id && b.kind == fluid::VelocityBoundary::Kind::outflow);
    if (!out) parts.push_back(id);
  }
  dirichlet_ = io::dirichlet_face_flags(m, parts);
}

void FluidFrames::write(const fluid::NavierStokes& ns) {
  const std::array<fluid::Vector, 3>& u = ns.velocity();
  io::FluidFieldOptions opt;
  opt.dirichlet_face = dirichlet_;
  const io::FluidFields f = io::derive_fluid_fields(mesh_, {u[0], u[1], u[2]}, opt);
  const fluid::Vector p = ns.pressure();
  writer_.write(ns.time(),
                {io::vector_field("velocity", f.cell_velocity), io::scalar_field("pressure", p),
                 io::scalar_field("divergence", f.cell_divergence),
                 io::vector_field("vorticity", f.cell_vorticity)},
                {io::vector_field("velocity", f.vertex_velocity)});
}

}  // namespace tumble::app
