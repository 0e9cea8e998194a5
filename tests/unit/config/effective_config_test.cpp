/// effective_config_toml: the effective configuration reads back (load_case) to exactly the
/// same parameters and the same text, from another folder too (the particle file path is
/// written absolute), and a minimal case gets every documented default of docs/case-file.md.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "config/case_schema.hpp"
#include "dem/particle_init.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tumble;

std::string dir(const std::string& name) {
  const std::string d = std::string(TUMBLE_TEST_TMP) + "/effective_config/" + name;
  fs::create_directories(d);
  return d;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// The text without its '#' comment lines (they name the file it was read from).
std::string without_comments(const std::string& text) {
  std::string out, line;
  std::istringstream in(text);
  while (std::getline(in, line))
    if (line.empty() || line[0] != '#') out += line + "\n";
  return out;
}

// Every key of the schema with a non-default value, numbers that need all 17 digits, a string
// that needs escapes, all wall kinds, both fill kinds, a particle file and tracked ids.
const std::string kFull = R"(
[run]
name = "full \"round\" trip \\ case"
t_end = 0.30000000000000004
progress_interval = 0.5
checkpoint_interval = 0.1

[output]
directory = "results/full"
frame_interval = 1e-3
series_interval = 2.5e-4
write_walls = false

[dem]
dt = 1.0000000000000002e-6
gravity = [0.5, -1, -9.80665]
fluid_density = 998.2
domain_min = [-0.1, -0.1, -0.05]
domain_max = [0.1, 0.1, 0.3]

[dem.contact]
normal = "hertz_jkr"
damping = "none"
tangential = "spring_coulomb"
rolling = "spring_slider"

[dem.integrator]
kind = "velocity_verlet"
gear_order_translation = 5
gear_order_rotation = 4

[dem.neighbours]
skin = 4e-4
rebuild_fraction = 0.4

[[dem.materials]]
name = "glass"
youngs_modulus = 6.3e10
poisson_ratio = 0.24
density = 2500
friction_static = 0.6
friction_dynamic = 0.45
tangential_stiffness = 1.5e4
tangential_damping = 0.01
rolling_stiffness = 2e-5
rolling_damping = 1e-9
rolling_critical_torque = 3e-7
dissipative_factor = 1.1e-7

[[dem.materials]]
name = "steel"
youngs_modulus = 2e11
poisson_ratio = -0.2
density = 7800
friction_static = 0.3
friction_dynamic = 0.3
tangential_stiffness = 1e5
rolling_stiffness = 1e-4

[[dem.adhesion]]
materials = ["glass", "steel"]
work_of_adhesion = 0.015

[[dem.walls]]
name = "floor"
kind = "plane"
material = "steel"
work_of_adhesion = 0.02
velocity = [0.01, 0, 0]
point = [0, 0, -0.05]
normal = [0, 0.1, 1]

[[dem.walls]]
name = "container"
kind = "box"
material = "steel"
box_min = [-0.1, -0.1, -0.05]
box_max = [0.1, 0.1, 0.3]

[[dem.walls]]
kind = "cylinder"
material = "glass"
point = [0, 0, 0.1]
axis = [0, 0, 2]
radius = 0.09
inside = true

[[dem.walls]]
name = "tube"
kind = "revolution"
material = "glass"
axis = [0, 0, 1]
inside = false
profile = [[0, 0.001], [0.05, 0.002], [0.1, 0.001]]

[dem.particles]
file = "particles.csv"

[[dem.fill]]
kind = "random"
region_min = [-0.05, -0.05, 0.1]
region_max = [0.05, 0.05, 0.2]
count = 50
radius = 2e-3
radius_spread = 0.2
material = "glass"
velocity = [0, 0, -0.5]
seed = 4294967295

[[dem.fill]]
kind = "lattice"
packing = "hexagonal"
region_min = [-0.05, -0.05, 0.2]
region_max = [0.05, 0.05, 0.29]
count = 20
radius = 3e-3
material = "steel"

[dem.track]
ids = [0, 3, 1]
)";

const std::string kCsv =
    "x,y,z,radius,vx,vy,vz,wx,wy,wz,material\n"
    "0.0,0.03,0.02,0.004,0,0,0,0,0,0,glass\n"
    "0.02,-0.03,0.02,0.004,0.1,0,0,0,0,5,steel\n";

void expect_same(const config::CaseParams& a, const config::CaseParams& b) {
  EXPECT_EQ(a.run.name, b.run.name);
  EXPECT_EQ(a.run.t_end, b.run.t_end);
  EXPECT_EQ(a.run.progress_interval, b.run.progress_interval);
  EXPECT_EQ(a.run.checkpoint_interval, b.run.checkpoint_interval);
  EXPECT_EQ(a.output.directory, b.output.directory);
  EXPECT_EQ(a.output.frame_interval, b.output.frame_interval);
  EXPECT_EQ(a.output.series_interval, b.output.series_interval);
  EXPECT_EQ(a.output.write_walls, b.output.write_walls);
  const dem::DemParams &d = a.dem, &e = b.dem;
  EXPECT_EQ(d.dt, e.dt);
  EXPECT_EQ(d.gravity, e.gravity);
  EXPECT_EQ(d.fluid_density, e.fluid_density);
  EXPECT_EQ(d.domain_min, e.domain_min);
  EXPECT_EQ(d.domain_max, e.domain_max);
  EXPECT_EQ(d.contact.normal, e.contact.normal);
  EXPECT_EQ(d.contact.damping, e.contact.damping);
  EXPECT_EQ(d.contact.tangential, e.contact.tangential);
  EXPECT_EQ(d.contact.rolling, e.contact.rolling);
  EXPECT_EQ(d.integrator.kind, e.integrator.kind);
  EXPECT_EQ(d.integrator.gear_order_translation, e.integrator.gear_order_translation);
  EXPECT_EQ(d.integrator.gear_order_rotation, e.integrator.gear_order_rotation);
  EXPECT_EQ(d.neighbours.skin, e.neighbours.skin);
  EXPECT_EQ(d.neighbours.rebuild_fraction, e.neighbours.rebuild_fraction);
  ASSERT_EQ(d.materials.size(), e.materials.size());
  for (std::size_t i = 0; i < d.materials.size(); ++i) {
    const auto &m = d.materials[i], &n = e.materials[i];
    EXPECT_EQ(m.name, n.name);
    EXPECT_EQ(m.youngs_modulus, n.youngs_modulus);
    EXPECT_EQ(m.poisson_ratio, n.poisson_ratio);
    EXPECT_EQ(m.density, n.density);
    EXPECT_EQ(m.friction_static, n.friction_static);
    EXPECT_EQ(m.friction_dynamic, n.friction_dynamic);
    EXPECT_EQ(m.tangential_stiffness, n.tangential_stiffness);
    EXPECT_EQ(m.tangential_damping, n.tangential_damping);
    EXPECT_EQ(m.rolling_stiffness, n.rolling_stiffness);
    EXPECT_EQ(m.rolling_damping, n.rolling_damping);
    EXPECT_EQ(m.rolling_critical_torque, n.rolling_critical_torque);
    EXPECT_EQ(m.dissipative_factor, n.dissipative_factor);
  }
  ASSERT_EQ(d.adhesion.size(), e.adhesion.size());
  for (std::size_t i = 0; i < d.adhesion.size(); ++i) {
    EXPECT_EQ(d.adhesion[i].material_a, e.adhesion[i].material_a);
    EXPECT_EQ(d.adhesion[i].material_b, e.adhesion[i].material_b);
    EXPECT_EQ(d.adhesion[i].work_of_adhesion, e.adhesion[i].work_of_adhesion);
  }
  ASSERT_EQ(d.walls.size(), e.walls.size());
  for (std::size_t i = 0; i < d.walls.size(); ++i) {
    const auto &w = d.walls[i], &v = e.walls[i];
    EXPECT_EQ(w.name, v.name);
    EXPECT_EQ(w.kind, v.kind);
    EXPECT_EQ(w.material, v.material);
    EXPECT_EQ(w.work_of_adhesion, v.work_of_adhesion);
    EXPECT_EQ(w.velocity, v.velocity);
    EXPECT_EQ(w.point, v.point);
    EXPECT_EQ(w.normal, v.normal);
    EXPECT_EQ(w.box_min, v.box_min);
    EXPECT_EQ(w.box_max, v.box_max);
    EXPECT_EQ(w.axis, v.axis);
    EXPECT_EQ(w.radius, v.radius);
    EXPECT_EQ(w.inside, v.inside);
    EXPECT_EQ(w.profile, v.profile);
  }
  ASSERT_EQ(d.particle_file.has_value(), e.particle_file.has_value());
  ASSERT_EQ(d.fills.size(), e.fills.size());
  for (std::size_t i = 0; i < d.fills.size(); ++i) {
    const auto &f = d.fills[i], &g = e.fills[i];
    EXPECT_EQ(f.kind, g.kind);
    EXPECT_EQ(f.packing, g.packing);
    EXPECT_EQ(f.region_min, g.region_min);
    EXPECT_EQ(f.region_max, g.region_max);
    EXPECT_EQ(f.count, g.count);
    EXPECT_EQ(f.radius, g.radius);
    EXPECT_EQ(f.radius_spread, g.radius_spread);
    EXPECT_EQ(f.material, g.material);
    EXPECT_EQ(f.velocity, g.velocity);
    EXPECT_EQ(f.seed, g.seed);
  }
  EXPECT_EQ(d.track.ids, e.track.ids);
}

TEST(EffectiveConfig, RoundTripFromAnotherFolderGivesSameParamsTextAndParticles) {
  const std::string src = dir("source"), copy = dir("copy");
  write(src + "/particles.csv", kCsv);
  write(src + "/case.toml", kFull);
  const config::CaseParams a = config::load_case(src + "/case.toml");
  // Spot checks that the full case was read as written (not silently defaulted).
  EXPECT_EQ(a.run.name, "full \"round\" trip \\ case");
  EXPECT_EQ(a.run.t_end, 0.1 + 0.2);  // 0.30000000000000004 exactly
  EXPECT_EQ(a.dem.walls.at(2).name, "wall2");
  EXPECT_EQ(a.dem.fills.at(0).seed, 4294967295u);
  EXPECT_EQ(a.dem.materials.at(1).poisson_ratio, -0.2);

  const std::string text = config::effective_config_toml(a);
  write(copy + "/effective.toml", text);
  const config::CaseParams b = config::load_case(copy + "/effective.toml");
  expect_same(a, b);
  EXPECT_EQ(without_comments(config::effective_config_toml(b)), without_comments(text));

  // The particle file is found from the copy's folder: the same particles come out.
  const dem::ParticleSet pa = dem::make_initial_particles(a.dem, a);
  const dem::ParticleSet pb = dem::make_initial_particles(b.dem, b);
  ASSERT_EQ(pa.size(), 2u + 50u + 20u);
  ASSERT_EQ(pb.size(), pa.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa.position[i], pb.position[i]);
    EXPECT_EQ(pa.radius[i], pb.radius[i]);
  }
}

TEST(EffectiveConfig, ParseCaseOfTextEqualsLoadCaseOfFile) {
  const std::string src = dir("parse");
  write(src + "/particles.csv", kCsv);
  write(src + "/case.toml", kFull);
  const config::CaseParams a = config::load_case(src + "/case.toml");
  const config::CaseParams b = config::parse_case(kFull, src + "/case.toml");
  expect_same(a, b);
  EXPECT_EQ(a.key_lines, b.key_lines);
}

/// A case with only the required keys.
const std::string kMinimal = R"(
[run]
t_end = 1
[dem]
dt = 1e-5
domain_min = [0, 0, 0]
domain_max = [1, 1, 1]
[[dem.materials]]
name = "m"
youngs_modulus = 1e7
density = 1000
tangential_stiffness = 1
rolling_stiffness = 1
[[dem.fill]]
region_min = [0, 0, 0]
region_max = [1, 1, 1]
count = 1
radius = 0.1
material = "m"
)";

TEST(EffectiveConfig, MinimalCaseGetsTheDocumentedDefaults) {
  const std::string& text = kMinimal;
  const config::CaseParams p = config::parse_case(text, dir("minimal") + "/case.toml");
  // Values of docs/case-file.md (written there independently of the code).
  EXPECT_EQ(p.run.name, "case");
  EXPECT_EQ(p.run.progress_interval, 2.0);
  EXPECT_EQ(p.run.checkpoint_interval, 0.0);
  EXPECT_EQ(p.output.directory, "out");
  EXPECT_EQ(p.output.frame_interval, 0.0);
  EXPECT_TRUE(p.output.write_walls);
  EXPECT_EQ(p.dem.gravity, (core::Vec3{0, 0, -9.81}));
  EXPECT_EQ(p.dem.fluid_density, 0.0);
  EXPECT_EQ(p.dem.contact.normal, dem::NormalLaw::hertz_jkr);
  EXPECT_EQ(p.dem.contact.damping, dem::NormalDamping::brilliantov);
  EXPECT_EQ(p.dem.contact.tangential, dem::TangentialLaw::spring_coulomb);
  EXPECT_EQ(p.dem.contact.rolling, dem::RollingLaw::spring_slider);
  EXPECT_EQ(p.dem.integrator.kind, dem::IntegratorKind::gear);
  EXPECT_EQ(p.dem.integrator.gear_order_translation, 4);
  EXPECT_EQ(p.dem.integrator.gear_order_rotation, 3);
  EXPECT_EQ(p.dem.neighbours.skin, 0.0);
  EXPECT_EQ(p.dem.neighbours.rebuild_fraction, 0.5);
  const dem::MaterialParams& m = p.dem.materials.at(0);
  EXPECT_EQ(m.poisson_ratio, 0.3);
  EXPECT_EQ(m.friction_static, 0.5);
  EXPECT_EQ(m.friction_dynamic, 0.4);
  EXPECT_EQ(m.dissipative_factor, 0.0);
  const dem::FillParams& f = p.dem.fills.at(0);
  EXPECT_EQ(f.kind, dem::FillKind::random);
  EXPECT_EQ(f.radius_spread, 0.0);
  EXPECT_EQ(f.seed, 1u);
  EXPECT_EQ(f.velocity, (core::Vec3{}));

  const std::string eff = config::effective_config_toml(p);
  for (const char* line :
       {"name = \"case\"\n", "t_end = 1.0\n", "progress_interval = 2.0\n", "write_walls = true\n",
        "gravity = [0.0, 0.0, -9.81]\n", "normal = \"hertz_jkr\"\n", "damping = \"brilliantov\"\n",
        "kind = \"gear\"\n", "gear_order_translation = 4\n", "rebuild_fraction = 0.5\n",
        "poisson_ratio = 0.3\n", "friction_dynamic = 0.4\n", "seed = 1\n", "ids = []\n"})
    EXPECT_NE(eff.find(line), std::string::npos) << "missing: " << line << "in\n" << eff;
}

}  // namespace

namespace {

/// The summary line of `section` (with its continuation lines), or "" when absent.
std::string summary_line(const std::string& summary, const std::string& section) {
  const std::size_t at = summary.find("    " + section + " ");
  if (at == std::string::npos) return "";
  std::size_t end = summary.find('\n', at);
  while (end != std::string::npos && summary.compare(end + 1, 6, "      ") == 0)
    end = summary.find('\n', end + 1);
  return summary.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

}  // namespace

// The settings part of `tumble check` comes from the key tables: a key given at a non-default
// value is listed, a key given at its documented default (docs/case-file.md: mu_s 0.5,
// rebuild_fraction 0.5) or left out is not, required keys always are, and a table all at its
// defaults says so.
TEST(SettingsSummary, ListsTheKeysNotAtTheirDefaultPerTable) {
  // The minimal case with mu_s and rebuild_fraction given at their defaults, nu not.
  std::string text = kMinimal;
  text.replace(text.find("[[dem.materials]]"), 0, "[dem.neighbours]\nrebuild_fraction = 0.5\n");
  text.replace(text.find("tangential_stiffness"), 0,
               "friction_static = 0.5\npoisson_ratio = 0.25\n");
  const config::CaseParams p = config::parse_case(text, dir("summary") + "/case.toml");
  const std::string s = config::settings_summary(p);
  const std::string material = summary_line(s, "[[dem.materials]]");
  for (const char* item : {"name = \"m\"", "youngs_modulus = ", "density = 1000",
                           "poisson_ratio = 0.25", "tangential_stiffness = 1"})
    EXPECT_NE(material.find(item), std::string::npos) << item << " missing in\n" << s;
  EXPECT_EQ(material.find("friction_static"), std::string::npos) << s;
  EXPECT_EQ(material.find("friction_dynamic"), std::string::npos) << s;
  EXPECT_EQ(summary_line(s, "[dem.neighbours]"), "    [dem.neighbours] defaults") << s;
  EXPECT_EQ(summary_line(s, "[dem.contact]"), "    [dem.contact] defaults") << s;
  EXPECT_NE(summary_line(s, "[run]").find("t_end = 1.0"), std::string::npos) << s;
  EXPECT_NE(summary_line(s, "[dem]").find("dt = 1e-05"), std::string::npos) << s;
  // Every line fits in 100 columns.
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) EXPECT_LE(line.size(), 100u) << line;
}
