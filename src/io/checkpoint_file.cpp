/// Checkpoint files (see checkpoint_file.hpp).
#include "io/checkpoint_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <system_error>
#include <type_traits>
#include <vector>

#include "core/enum_names.hpp"
#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_files.hpp"

namespace tumble::io {

namespace fs = std::filesystem;

static_assert(sizeof(core::Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<core::Vec3>);
static_assert(sizeof(int) == sizeof(std::int32_t));

namespace {

constexpr const char* kFormat = "tumble-checkpoint";

const double* doubles(const std::vector<core::Vec3>& v) {
  return v.empty() ? nullptr : &v.front().x;
}
double* doubles(std::vector<core::Vec3>& v) { return v.empty() ? nullptr : &v.front().x; }

std::int64_t i64(std::size_t v) { return static_cast<std::int64_t>(v); }

/// Contact histories as columns (structure of arrays) for the file.
struct HistoryColumns {
  std::vector<core::Vec3> tangential, rolling;
  std::vector<double> a0, root;
  std::vector<std::int32_t> flags;

  void push(const dem::contact::ContactHistory& h) {
    tangential.push_back(h.tangential_spring);
    rolling.push_back(h.rolling_spring);
    a0.push_back(h.jkr_a0);
    root.push_back(h.jkr_root);
    flags.push_back(h.flags);
  }
  dem::contact::ContactHistory at(std::size_t k) const {
    dem::contact::ContactHistory h;
    h.tangential_spring = tangential[k];
    h.rolling_spring = rolling[k];
    h.jkr_a0 = a0[k];
    h.jkr_root = root[k];
    h.flags = static_cast<std::uint8_t>(flags[k]);
    return h;
  }
  void write(hid_t g) const {
    const hsize_t m = a0.size();
    h5::write_dataset(g, "tangential_spring", doubles(tangential), {m, 3});
    h5::write_dataset(g, "rolling_spring", doubles(rolling), {m, 3});
    h5::write_dataset(g, "jkr_a0", a0.data(), {m});
    h5::write_dataset(g, "jkr_root", root.data(), {m});
    h5::write_dataset(g, "flags", flags.data(), {m});
  }
  void read(hid_t g, hsize_t m) {
    tangential.resize(m);
    rolling.resize(m);
    a0.resize(m);
    root.resize(m);
    flags.resize(m);
    h5::read_dataset(g, "tangential_spring", doubles(tangential), {m, 3});
    h5::read_dataset(g, "rolling_spring", doubles(rolling), {m, 3});
    h5::read_dataset(g, "jkr_a0", a0.data(), {m});
    h5::read_dataset(g, "jkr_root", root.data(), {m});
    h5::read_dataset(g, "flags", flags.data(), {m});
    for (std::int32_t f : flags)
      if (f < 0 || f > 255) throw core::Error(fmt::format("contact flags out of range ({})", f));
  }
};

/// A contact-history group: the two key columns of the records (the pair's ids, or the
/// particle id and the wall surface), then the history columns, one row per record.
template <class Record, class A, class B>
void write_history_group(hid_t parent, const char* name, const std::vector<Record>& records,
                         const char* a_name, A Record::*a, const char* b_name, B Record::*b) {
  h5::Group g = h5::create_group(parent, name);
  std::vector<A> ka;
  std::vector<B> kb;
  HistoryColumns cols;
  for (const Record& r : records) {
    ka.push_back(r.*a);
    kb.push_back(r.*b);
    cols.push(r.history);
  }
  h5::write_dataset(g.get(), a_name, ka.data(), {ka.size()});
  h5::write_dataset(g.get(), b_name, kb.data(), {kb.size()});
  cols.write(g.get());
}

template <class Record, class A, class B>
std::vector<Record> read_history_group(hid_t parent, const char* name, const char* a_name,
                                       A Record::*a, const char* b_name, B Record::*b) {
  h5::Group g = h5::open_group(parent, name);
  const std::vector<hsize_t> shape = h5::dataset_shape(g.get(), a_name);
  const hsize_t m = shape.empty() ? 0 : shape[0];
  std::vector<A> ka(m);
  std::vector<B> kb(m);
  h5::read_dataset(g.get(), a_name, ka.data(), {m});
  h5::read_dataset(g.get(), b_name, kb.data(), {m});
  HistoryColumns cols;
  cols.read(g.get(), m);
  std::vector<Record> out(m);
  for (std::size_t k = 0; k < m; ++k) {
    out[k].*a = ka[k];
    out[k].*b = kb[k];
    out[k].history = cols.at(k);
  }
  return out;
}

void write_particles(hid_t g, const dem::ParticleSet& p) {
  const hsize_t n = p.size();
  h5::write_dataset(g, "id", p.id.data(), {n});
  h5::write_dataset(g, "material", p.material.data(), {n});
  h5::write_dataset(g, "radius", p.radius.data(), {n});
  h5::write_dataset(g, "mass", p.mass.data(), {n});
  h5::write_dataset(g, "inv_mass", p.inv_mass.data(), {n});
  h5::write_dataset(g, "inv_inertia", p.inv_inertia.data(), {n});
  h5::write_dataset(g, "position", doubles(p.position), {n, 3});
  h5::write_dataset(g, "velocity", doubles(p.velocity), {n, 3});
  h5::write_dataset(g, "omega", doubles(p.omega), {n, 3});
  h5::write_dataset(g, "force", doubles(p.force), {n, 3});
  h5::write_dataset(g, "torque", doubles(p.torque), {n, 3});
  h5::write_dataset(g, "external_force", doubles(p.external_force), {n, 3});
  h5::write_dataset(g, "external_torque", doubles(p.external_torque), {n, 3});
  h5::write_dataset(g, "contacts", p.contacts.data(), {n});
}

dem::ParticleSet read_particles(hid_t g) {
  const std::vector<hsize_t> shape = h5::dataset_shape(g, "id");
  if (shape.size() != 1) throw core::Error("particles/id is not one-dimensional");
  const hsize_t n = shape[0];
  dem::ParticleSet p;
  auto scalars = [&](const char* name, auto& v) {
    v.resize(n);
    h5::read_dataset(g, name, v.data(), {n});
  };
  auto vectors = [&](const char* name, std::vector<core::Vec3>& v) {
    v.resize(n);
    h5::read_dataset(g, name, doubles(v), {n, 3});
  };
  scalars("id", p.id);
  scalars("material", p.material);
  scalars("radius", p.radius);
  scalars("mass", p.mass);
  scalars("inv_mass", p.inv_mass);
  scalars("inv_inertia", p.inv_inertia);
  vectors("position", p.position);
  vectors("velocity", p.velocity);
  vectors("omega", p.omega);
  vectors("force", p.force);
  vectors("torque", p.torque);
  vectors("external_force", p.external_force);
  vectors("external_torque", p.external_torque);
  scalars("contacts", p.contacts);
  // Not checkpointed: the coupling sets the semi-implicit drag at the start of every DEM
  // sub-cycle, and a checkpoint is written between sub-cycles.
  p.external_drag.assign(n, 0.0);
  p.external_drag_velocity.assign(n, core::Vec3{});
  return p;
}

void write_integrator(hid_t g, const dem::IntegratorState& s) {
  h5::write_attribute(g, "kind", std::string(core::to_string(s.kind)));
  h5::write_attribute(g, "order_translation", std::int64_t{s.order_translation});
  h5::write_attribute(g, "order_rotation", std::int64_t{s.order_rotation});
  h5::write_attribute(g, "dt", s.dt);
  std::string names;
  for (const dem::IntegratorArray& a : s.arrays) {
    if (a.name.empty() || a.name.find(',') != std::string::npos)
      throw core::Error(fmt::format("checkpoint: invalid integrator array name '{}'", a.name));
    names += (names.empty() ? "" : ",") + a.name;
    h5::write_dataset(g, a.name, doubles(a.values), {a.values.size(), 3});
  }
  h5::write_attribute(g, "arrays", names);
}

dem::IntegratorState read_integrator(hid_t g, hsize_t n) {
  dem::IntegratorState s;
  const std::string kind = h5::read_attribute_string(g, "kind");
  const auto k = core::enum_from_string<dem::IntegratorKind>(kind);
  if (!k) throw core::Error(fmt::format("unknown integrator kind '{}'", kind));
  s.kind = *k;
  s.order_translation = static_cast<int>(h5::read_attribute_int64(g, "order_translation"));
  s.order_rotation = static_cast<int>(h5::read_attribute_int64(g, "order_rotation"));
  s.dt = h5::read_attribute_double(g, "dt");
  const std::string names = h5::read_attribute_string(g, "arrays");
  std::size_t start = 0;
  while (start < names.size()) {
    const std::size_t end = std::min(names.find(',', start), names.size());
    dem::IntegratorArray a{names.substr(start, end - start), std::vector<core::Vec3>(n)};
    h5::read_dataset(g, a.name, doubles(a.values), {n, 3});
    s.arrays.push_back(std::move(a));
    start = end + 1;
  }
  return s;
}

void write_dem(hid_t f, const dem::DemState& d) {
  h5::write_attribute(f, "time", d.time);
  h5::write_attribute(f, "steps", i64(d.steps));
  h5::write_attribute(f, "dt", d.dt);
  h5::write_attribute(f, "material_count", i64(d.material_count));
  h5::write_attribute(f, "wall_surface_count", i64(d.wall_surface_count));
  {
    h5::Group g = h5::create_group(f, "particles");
    write_particles(g.get(), d.particles);
  }
  {
    h5::Group g = h5::create_group(f, "integrator");
    write_integrator(g.get(), d.integrator);
  }
  {
    h5::Group g = h5::create_group(f, "neighbours");
    h5::write_attribute(g.get(), "builds", i64(d.list_builds));
    if (!d.list_positions.empty())
      h5::write_dataset(g.get(), "build_position", doubles(d.list_positions),
                        {d.list_positions.size(), 3});
  }
  {
    h5::Group contacts = h5::create_group(f, "contacts");
    write_history_group(contacts.get(), "pairs", d.pair_history, "id_i",
                        &dem::PairHistoryRecord::id_i, "id_j", &dem::PairHistoryRecord::id_j);
    write_history_group(contacts.get(), "walls", d.wall_history, "particle_id",
                        &dem::WallHistoryRecord::particle_id, "surface",
                        &dem::WallHistoryRecord::surface);
  }
  {
    h5::Group g = h5::create_group(f, "statistics");
    const dem::DemStatistics& st = d.statistics;
    h5::write_attribute(g.get(), "contacts", i64(st.contacts));
    h5::write_attribute(g.get(), "wall_contacts", i64(st.wall_contacts));
    h5::write_attribute(g.get(), "max_overlap_ratio", st.max_overlap_ratio);
    h5::write_attribute(g.get(), "rebuilds", i64(st.rebuilds));
    h5::write_attribute(g.get(), "pair_list_size", i64(st.pair_list_size));
  }
}

void write_file(const fs::path& path, const Checkpoint& c) {
  if (c.kind != "dem" && c.kind != "fluid" && c.kind != "coupled")
    throw core::Error(fmt::format("checkpoint: unknown run kind '{}'", c.kind));
  if (c.dem.has_value() != (c.kind != "fluid") || c.fluid.has_value() != (c.kind != "dem") ||
      (c.coupling.has_value() && c.kind != "coupled"))
    throw core::Error(fmt::format("checkpoint: the parts present do not fit a {} run", c.kind));
  h5::File file = h5::create_file(path);
  const hid_t f = file.get();
  h5::write_attribute(f, "format", std::string(kFormat));
  h5::write_attribute(f, "version", kCheckpointVersion);
  h5::write_attribute(f, "case_name", c.case_name);
  h5::write_attribute(f, "kind", c.kind);
  h5::write_attribute(f, "index", c.index);
  h5::write_attribute(f, "time", c.time);
  h5::write_attribute(f, "steps", c.steps);
  h5::write_attribute(f, "dt", c.dt);
  if (c.dem) {
    h5::Group g = h5::create_group(f, "dem");
    write_dem(g.get(), *c.dem);
  }
  if (c.fluid) {
    {
      h5::Group g = h5::create_group(f, "fluid");
      write_fluid_state(g.get(), *c.fluid);
    }
    h5::Group g = h5::create_group(f, "time_stepping");
    write_fluid_stepping(g.get(), c.fluid_stepping);
  }
  if (c.coupling) {
    const CouplingCheckpoint& k = *c.coupling;
    if (k.constraint_velocity.size() != k.constraint_omega.size())
      throw core::Error("checkpoint: constraint velocities and angular velocities differ in count");
    h5::Group g = h5::create_group(f, "coupling");
    h5::write_dataset(g.get(), "constraint_velocity", doubles(k.constraint_velocity),
                      {k.constraint_velocity.size(), 3});
    h5::write_dataset(g.get(), "constraint_omega", doubles(k.constraint_omega),
                      {k.constraint_omega.size(), 3});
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

std::size_t count(hid_t loc, const std::string& name) {
  const std::int64_t v = h5::read_attribute_int64(loc, name);
  if (v < 0) throw core::Error(fmt::format("attribute '{}' is negative", name));
  return static_cast<std::size_t>(v);
}

dem::DemState read_dem(hid_t f) {
  dem::DemState d;
  d.time = h5::read_attribute_double(f, "time");
  d.steps = count(f, "steps");
  d.dt = h5::read_attribute_double(f, "dt");
  d.material_count = count(f, "material_count");
  d.wall_surface_count = count(f, "wall_surface_count");
  d.particles = read_particles(h5::open_group(f, "particles").get());
  const hsize_t n = d.particles.size();
  d.integrator = read_integrator(h5::open_group(f, "integrator").get(), n);
  {
    h5::Group g = h5::open_group(f, "neighbours");
    d.list_builds = count(g.get(), "builds");
    if (h5::has_member(g.get(), "build_position")) {
      d.list_positions.resize(n);
      h5::read_dataset(g.get(), "build_position", doubles(d.list_positions), {n, 3});
    }
  }
  {
    h5::Group contacts = h5::open_group(f, "contacts");
    d.pair_history =
        read_history_group(contacts.get(), "pairs", "id_i", &dem::PairHistoryRecord::id_i, "id_j",
                           &dem::PairHistoryRecord::id_j);
    d.wall_history = read_history_group(contacts.get(), "walls", "particle_id",
                                        &dem::WallHistoryRecord::particle_id, "surface",
                                        &dem::WallHistoryRecord::surface);
  }
  {
    h5::Group g = h5::open_group(f, "statistics");
    dem::DemStatistics& st = d.statistics;
    st.contacts = count(g.get(), "contacts");
    st.wall_contacts = count(g.get(), "wall_contacts");
    st.max_overlap_ratio = h5::read_attribute_double(g.get(), "max_overlap_ratio");
    st.rebuilds = count(g.get(), "rebuilds");
    st.pair_list_size = count(g.get(), "pair_list_size");
  }
  return d;
}

std::vector<core::Vec3> read_vectors(hid_t g, const char* name) {
  const std::vector<hsize_t> shape = h5::dataset_shape(g, name);
  if (shape.size() != 2 || shape[1] != 3)
    throw core::Error(fmt::format("coupling/{} is not N x 3", name));
  std::vector<core::Vec3> v(shape[0]);
  h5::read_dataset(g, name, doubles(v), {shape[0], 3});
  return v;
}

Checkpoint read_file(const fs::path& path) {
  h5::File file = h5::open_file_read(path);
  const hid_t f = file.get();
  Checkpoint c;
  if (H5Aexists(f, "format") <= 0 || h5::read_attribute_string(f, "format") != kFormat) {
    const std::string format =
        H5Aexists(f, "format") > 0 ? h5::read_attribute_string(f, "format") : std::string();
    if (format == "tumble-fluid-run-checkpoint")
      throw core::Error(
          "the checkpoint of a fluid run in the format of tumble before the one "
          "run loop (version 1); this tumble reads checkpoint version 2: continue "
          "that run with the tumble that wrote it");
    throw core::Error("not a tumble checkpoint (no attribute format = 'tumble-checkpoint')");
  }
  if (const std::int64_t v = h5::read_attribute_int64(f, "version"); v != kCheckpointVersion)
    throw core::Error(fmt::format(
        "checkpoint format version {}, this tumble reads version {}{}", v, kCheckpointVersion,
        v == 1 ? " (version 1 is tumble before the one run loop: continue that run with the "
                 "tumble that wrote it)"
               : ""));
  c.case_name = h5::read_attribute_string(f, "case_name");
  c.kind = h5::read_attribute_string(f, "kind");
  if (c.kind != "dem" && c.kind != "fluid" && c.kind != "coupled")
    throw core::Error(fmt::format("unknown run kind '{}'", c.kind));
  c.index = static_cast<std::int64_t>(count(f, "index"));
  c.time = h5::read_attribute_double(f, "time");
  c.steps = static_cast<std::int64_t>(count(f, "steps"));
  c.dt = h5::read_attribute_double(f, "dt");
  if (!std::isfinite(c.time) || !(c.dt > 0))
    throw core::Error(fmt::format("invalid clock: time {} s, dt {} s", c.time, c.dt));
  const bool wants_dem = c.kind != "fluid", wants_fluid = c.kind != "dem";
  if (h5::has_member(f, "dem") != wants_dem || h5::has_member(f, "fluid") != wants_fluid)
    throw core::Error(fmt::format("the groups /dem and /fluid do not fit a {} run", c.kind));
  if (wants_dem) c.dem = read_dem(h5::open_group(f, "dem").get());
  if (wants_fluid) {
    c.fluid = read_fluid_state(h5::open_group(f, "fluid").get());
    c.fluid_stepping = read_fluid_stepping(h5::open_group(f, "time_stepping").get());
  }
  if (h5::has_member(f, "coupling")) {
    if (c.kind != "coupled") throw core::Error("a /coupling group in a " + c.kind + " run");
    h5::Group g = h5::open_group(f, "coupling");
    CouplingCheckpoint k;
    k.constraint_velocity = read_vectors(g.get(), "constraint_velocity");
    k.constraint_omega = read_vectors(g.get(), "constraint_omega");
    if (k.constraint_velocity.size() != k.constraint_omega.size())
      throw core::Error("coupling: constraint velocities and angular velocities differ in count");
    c.coupling = std::move(k);
  }
  {
    h5::Group g = h5::open_group(f, "output");
    c.output.next_frame = static_cast<std::int64_t>(count(g.get(), "next_frame"));
    c.output.next_series = static_cast<std::int64_t>(count(g.get(), "next_series"));
    c.output.next_checkpoint = static_cast<std::int64_t>(count(g.get(), "next_checkpoint"));
    c.output.frame_count = static_cast<std::int64_t>(count(g.get(), "frame_count"));
  }
  return c;
}

}  // namespace

void write_checkpoint(const fs::path& path, const Checkpoint& c) {
  write_file_atomic(path, [&](const fs::path& tmp) { write_file(tmp, c); });
}

void require_hdf5_file(const fs::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw core::InputError(file, 0, "", "cannot open the checkpoint (no such regular file)");
  h5::QuietErrors quiet;
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw core::InputError(file, 0, "", "not a checkpoint: the file is not HDF5");
}

Checkpoint read_checkpoint(const fs::path& path) {
  return read_checkpoint_with(path, [](const fs::path& p) { return read_file(p); });
}

CheckpointWriter::CheckpointWriter(fs::path directory) : directory_(std::move(directory)) {}

fs::path CheckpointWriter::path(std::int64_t index) const {
  return directory_ / "checkpoints" / fmt::format("checkpoint_{:06d}.h5", index);
}

fs::path CheckpointWriter::write(const Checkpoint& c) {
  const fs::path file = path(c.index);
  create_output_directory(file.parent_path());
  write_checkpoint(file, c);
  replace_with_link(file, latest_path());
  return file;
}

}  // namespace tumble::io
