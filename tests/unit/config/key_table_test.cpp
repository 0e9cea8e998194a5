/// The declarative key tables (config/key_table.hpp, config/key_tables.hpp): one table drives
/// the reader and the effective configuration, so that a key added to a table is read (with
/// its default from the struct, its bound and the reader's messages) and written back; the
/// tables of [run], [output] and [coupling] give exactly the lines of the effective
/// configuration, a key of another kind is rejected with the table's reason and left out of
/// the effective configuration, and every key of every table is documented in
/// docs/case-file.md with the table's default.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "config/case_schema.hpp"
#include "config/key_tables.hpp"
#include "core/error.hpp"

namespace {

using namespace tumble;
using config::Need;

struct Toy {
  double x = 1.5;
  double y = 0;
  int n = 3;
  bool flag = true;
  std::string label = "toy";
  coupling::LoadMethod loads = coupling::LoadMethod::staircase;
  std::optional<double> limit;
};

config::KeyTable<Toy> toy_keys() {
  return {config::number_key("x", &Toy::x, Need::defaulted, config::positive(), "x"),
          config::integer_key("n", &Toy::n, Need::defaulted, 0, 10, "n"),
          config::bool_key("flag", &Toy::flag, "flag"),
          config::string_key("label", &Toy::label, "label"),
          config::enum_key("loads", &Toy::loads, "loads")};
}

/// Reads [toy] of `text` with `keys` (finish() included).
Toy read_toy(const std::string& text, const config::KeyTable<Toy>& keys) {
  const toml::table root = toml::parse(text);
  config::ReadContext ctx{"toy.toml", nullptr};
  config::TableReader r(root["toy"].as_table(), "toy", 1, ctx);
  Toy t;
  config::read_keys(r, keys, t);
  r.finish();
  return t;
}

TEST(KeyTable, ReadsDefaultsFromTheStructAndGivenValues) {
  const Toy d = read_toy("[toy]\n", toy_keys());
  EXPECT_EQ(d.x, 1.5);
  EXPECT_EQ(d.n, 3);
  EXPECT_TRUE(d.flag);
  EXPECT_EQ(d.label, "toy");
  EXPECT_EQ(d.loads, coupling::LoadMethod::staircase);
  const Toy t = read_toy("[toy]\nx = 2\nn = 7\nflag = false\nlabel = \"a\"\nloads = \"lebedev\"\n",
                         toy_keys());
  EXPECT_EQ(t.x, 2.0);
  EXPECT_EQ(t.n, 7);
  EXPECT_FALSE(t.flag);
  EXPECT_EQ(t.label, "a");
  EXPECT_EQ(t.loads, coupling::LoadMethod::lebedev);
  EXPECT_EQ(config::write_keys(toy_keys(), t),
            "x = 2.0\nn = 7\nflag = false\nlabel = \"a\"\nloads = \"lebedev\"\n");
  // The documented defaults and admissible values come from the same table.
  const config::KeyTable<Toy> keys = toy_keys();
  EXPECT_EQ(keys[0].default_text, "1.5");
  EXPECT_EQ(keys[0].allowed, "> 0");
  EXPECT_EQ(keys[1].allowed, "integer in [0, 10]");
  EXPECT_EQ(keys[4].default_text, "\"staircase\"");
  EXPECT_EQ(keys[4].allowed, "'lebedev', 'staircase'");
}

TEST(KeyTable, ErrorsAreTheReadersWithTheKeyPath) {
  auto error = [](const std::string& text) -> std::string {
    try {
      read_toy(text, toy_keys());
    } catch (const core::InputError& e) {
      return e.key() + ": " + e.what();
    }
    return "no error";
  };
  EXPECT_NE(error("[toy]\nx = -1\n").find("toy.x: "), std::string::npos);
  EXPECT_NE(error("[toy]\nx = -1\n").find("must be > 0"), std::string::npos);
  EXPECT_NE(error("[toy]\nn = 11\n").find("toy.n: "), std::string::npos);
  EXPECT_NE(error("[toy]\nloads = \"lebedew\"\n").find("did you mean 'lebedev'"),
            std::string::npos);
  EXPECT_NE(error("[toy]\nlabell = \"a\"\n").find("did you mean 'toy.label'"), std::string::npos);
}

/// The point of the table: one added entry is known to the reader (no unknown-key error, its
/// value read, its default otherwise) and written back.
TEST(KeyTable, AKeyAddedToTheTableIsReadAndWritten) {
  const std::string text = "[toy]\ny = 0.25\n";
  EXPECT_THROW(read_toy(text, toy_keys()), core::InputError);  // unknown key 'y'
  config::KeyTable<Toy> more = toy_keys();
  more.push_back(config::number_key("y", &Toy::y, Need::required, config::any_number(), "y"));
  const Toy t = read_toy(text, more);
  EXPECT_EQ(t.y, 0.25);
  const std::string written = config::write_keys(more, t);
  EXPECT_NE(written.find("\ny = 0.25\n"), std::string::npos) << written;
  EXPECT_EQ(read_toy("[toy]\n" + written, more).y, 0.25);     // and read back
  EXPECT_THROW(read_toy("[toy]\n", more), core::InputError);  // required: no default
  // Written only where it applies.
  more.back() = config::written_if(
      more.back(), std::function<bool(const Toy&)>([](const Toy& x) { return x.flag; }));
  Toy off = t;
  off.flag = false;
  EXPECT_EQ(config::write_keys(more, off).find("y ="), std::string::npos);
}

/// A key that applies only to some values of an earlier key (a kind) is rejected with the
/// table's reason otherwise, and written only where it applies; an optional key without a
/// default is written only when given.
TEST(KeyTable, KeysOfOtherKindsAreRejectedAndNotWritten) {
  config::KeyTable<Toy> keys = toy_keys();
  keys.push_back(config::only_if(
      config::optional_number_key("limit", &Toy::limit, config::positive(), "limit"),
      [](const Toy& t) { return t.loads == coupling::LoadMethod::lebedev; },
      [](const Toy& t) {
        return "not used with loads = '" + std::string(core::to_string(t.loads)) + "'";
      }));
  EXPECT_EQ(keys.back().doc_default, "none");
  const Toy t = read_toy("[toy]\nloads = \"lebedev\"\nlimit = 2\n", keys);
  EXPECT_EQ(t.limit, 2.0);
  EXPECT_NE(config::write_keys(keys, t).find("\nlimit = 2.0\n"), std::string::npos);
  const Toy absent = read_toy("[toy]\nloads = \"lebedev\"\n", keys);
  EXPECT_FALSE(absent.limit.has_value());
  EXPECT_EQ(config::write_keys(keys, absent).find("limit"), std::string::npos);
  try {
    read_toy("[toy]\nlimit = 2\n", keys);
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.key(), "toy.limit");
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("not used with loads = 'staircase'"), std::string::npos)
        << e.what();
  }
  Toy staircase;
  staircase.limit = 1.0;  // built in code: still not written where it does not apply
  EXPECT_EQ(config::write_keys(keys, staircase).find("limit"), std::string::npos);
}

/// The lines of `section` ("[run]") of an effective configuration.
std::string section_of(const std::string& text, const std::string& section) {
  const std::size_t at = text.find("\n" + section + "\n");
  if (at == std::string::npos) return "";
  const std::size_t begin = at + section.size() + 2;
  const std::size_t end = text.find("\n\n", begin);
  return text.substr(begin, end == std::string::npos ? std::string::npos : end - begin + 1);
}

/// Every key of `keys` has a row "| `key` | unit | default |" (without the unit column when
/// !unit) in the section of docs/case-file.md starting at `heading` (up to the next heading of
/// the same or a higher level), with the table's default ("required" without).
template <class S>
void expect_documented(const config::KeyTable<S>& keys, const std::string& heading,
                       bool unit = true) {
  std::ifstream in(std::string(TUMBLE_SOURCE_DIR) + "/docs/case-file.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::size_t begin = doc.find("\n" + heading + "\n");
  ASSERT_NE(begin, std::string::npos) << heading;
  const std::string level = heading.substr(0, heading.find(' ') + 1);  // "## " or "### "
  std::size_t end = doc.find("\n## ", begin + 1);
  if (level == "### ") end = std::min(end, doc.find("\n### ", begin + 1));
  const std::string part = doc.substr(begin, end - begin);
  for (const auto& k : keys) {
    const std::string row = "\n| `" + std::string(k.name) + "` | ";
    const std::size_t r = part.find(row);
    ASSERT_NE(r, std::string::npos) << heading << ": key " << k.name << " not documented";
    const std::size_t def_begin = unit ? part.find(" | ", r + row.size()) + 3 : r + row.size();
    const std::size_t def_end = part.find(" | ", def_begin);
    const std::string def = part.substr(def_begin, def_end - def_begin);
    const std::string want = !k.doc_default.empty()   ? k.doc_default
                             : k.default_text.empty() ? "required"
                                                      : "`" + k.default_text + "`";
    EXPECT_EQ(def, want) << heading << ": key " << k.name;
  }
}

TEST(KeyTables, DriveTheEffectiveConfigurationAndAreDocumented) {
  const config::CaseParams p =
      config::load_case(std::string(TUMBLE_SOURCE_DIR) + "/cases/ten_cate_e4/case_demo.toml");
  ASSERT_TRUE(p.coupled());
  const std::string text = config::effective_config_toml(p);
  EXPECT_EQ(section_of(text, "[run]"), config::write_keys(config::run_keys(), p.run));
  EXPECT_EQ(section_of(text, "[output]"), config::write_keys(config::output_keys(), p.output));
  EXPECT_EQ(section_of(text, "[coupling]"),
            config::write_keys(config::coupling_keys(), p.coupling));
  // Each key once per table.
  std::set<std::string_view> names;
  for (const auto& k : config::coupling_keys()) EXPECT_TRUE(names.insert(k.name).second);

  expect_documented(config::run_keys(), "## [run]");
  expect_documented(config::output_keys(), "## [output]");
  expect_documented(config::coupling_keys(), "## Coupling");
  expect_documented(config::fluid_keys(), "### [fluid]");
  expect_documented(config::dem_keys(), "## [dem]");
  expect_documented(config::contact_keys(), "## [dem.contact]", false);
  expect_documented(config::integrator_keys(), "## [dem.integrator]", false);
  expect_documented(config::neighbour_keys(), "## [dem.neighbours]");
  expect_documented(config::material_keys(), "## [[dem.materials]]");
  expect_documented(config::adhesion_keys(), "## [[dem.adhesion]]");
  expect_documented(config::wall_keys(), "## [[dem.walls]]");
  expect_documented(config::particle_file_keys(), "## [dem.particles]", false);
  expect_documented(config::fill_keys(), "## [[dem.fill]]");
  expect_documented(config::track_keys(), "## [dem.track]", false);
  expect_documented(config::mesh_keys(), "### Keys of every kind");
  expect_documented(config::box_mesh_keys(), "### kind = \"box\"");
  expect_documented(config::tube_mesh_keys(), "### kind = \"tube\"");
  expect_documented(config::dfg_mesh_keys(), "### kind = \"dfg_channel\"");
  expect_documented(config::gmsh_mesh_keys(), "### kind = \"gmsh\"", false);
  expect_documented(config::fluid_time_keys(), "### [fluid.time]");
  expect_documented(config::fluid_stabilisation_keys(), "### [fluid.stabilisation]");
  expect_documented(config::fluid_nonlinear_keys(), "### [fluid.nonlinear]");
  expect_documented(config::fluid_steady_keys(), "### [fluid.steady]");
  expect_documented(config::fluid_boundary_keys(), "### [[fluid.boundary]]");
  expect_documented(config::fluid_force_keys(), "### [[fluid.force]]");
  expect_documented(config::fluid_probe_keys(), "### [[fluid.probe]]");
}

/// The [dem] tables give exactly their sections of the effective configuration too.
TEST(KeyTables, DriveTheDemAndFluidSections) {
  const config::CaseParams p =
      config::load_case(std::string(TUMBLE_SOURCE_DIR) + "/cases/ten_cate_e4/case_demo.toml");
  const std::string text = config::effective_config_toml(p);
  EXPECT_EQ(section_of(text, "[dem]"), config::write_keys(config::dem_keys(), p.dem));
  EXPECT_EQ(section_of(text, "[dem.contact]"),
            config::write_keys(config::contact_keys(), p.dem.contact));
  EXPECT_EQ(section_of(text, "[dem.integrator]"),
            config::write_keys(config::integrator_keys(), p.dem.integrator));
  EXPECT_EQ(section_of(text, "[dem.neighbours]"),
            config::write_keys(config::neighbour_keys(), p.dem.neighbours));
  EXPECT_EQ(section_of(text, "[[dem.materials]]"),
            config::write_keys(config::material_keys(), p.dem.materials.at(0)));
  EXPECT_EQ(section_of(text, "[fluid]"), config::write_keys(config::fluid_keys(), *p.fluid));
  EXPECT_EQ(section_of(text, "[fluid.time]"),
            config::write_keys(config::fluid_time_keys(), p.fluid->time));
  EXPECT_EQ(section_of(text, "[fluid.stabilisation]"),
            config::write_keys(config::fluid_stabilisation_keys(), p.fluid->stabilisation));
  EXPECT_EQ(section_of(text, "[fluid.nonlinear]"),
            config::write_keys(config::fluid_nonlinear_keys(), p.fluid->nonlinear));
  EXPECT_EQ(section_of(text, "[[dem.walls]]"),
            config::write_keys(config::wall_keys(), p.dem.walls.at(0)));
  EXPECT_EQ(section_of(text, "[mesh]"),
            config::write_keys(config::mesh_keys(), *p.mesh) +
                config::write_keys(config::box_mesh_keys(), p.mesh->box));
}

}  // namespace
