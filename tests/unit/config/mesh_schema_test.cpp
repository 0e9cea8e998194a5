/// The [mesh] table of the case-file schema (config/mesh_schema.hpp, docs/case-file.md "Mesh"):
/// every error class (unknown key with a suggestion, missing key, wrong type, unknown kind, key
/// of another kind, non-physical value, inconsistent entries, profile CSV rows) is a
/// core::InputError naming the file, the line and the key path; omitted keys get the documented
/// defaults; the effective configuration reads back to the same MeshParams and text (from
/// another folder too); [dem] may be left out only by a case with [mesh]; and the coarse
/// element counts of the schema are those of the generators.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config/case_schema.hpp"
#include "config/mesh_schema.hpp"
#include "core/error.hpp"
#include "mesh/box_generator.hpp"
#include "mesh/dfg_channel_generator.hpp"
#include "mesh/tube_generator.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tumble;
using config::MeshKind;
using config::MeshParams;
using core::InputError;

std::string dir(const std::string& name) {
  const std::string d = std::string(TUMBLE_TEST_TMP) + "/mesh_schema/" + name;
  fs::create_directories(d);
  return d;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const std::string kRun = "[run]\nt_end = 1\n\n";

/// 1-based line of the first occurrence of needle in text (0 if absent).
int line_containing(const std::string& text, const std::string& needle) {
  const std::size_t pos = text.find(needle);
  if (pos == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

std::string without_comments(const std::string& text) {
  std::string out, line;
  std::istringstream in(text);
  while (std::getline(in, line))
    if (line.empty() || line[0] != '#') out += line + "\n";
  return out;
}

struct MeshError {
  std::string name;
  std::string mesh;      ///< text after [run]
  std::string key;       ///< expected key path
  std::string at;        ///< text on the expected line
  std::string fragment;  ///< expected part of the message
};
void PrintTo(const MeshError& c, std::ostream* os) { *os << c.name; }

class MeshErrors : public ::testing::TestWithParam<MeshError> {};

TEST_P(MeshErrors, NameFileLineAndKey) {
  const MeshError& c = GetParam();
  const std::string text = kRun + c.mesh;
  const std::string path = dir("errors") + "/" + c.name + ".toml";
  write(path, text);
  const int line = line_containing(text, c.at);
  ASSERT_GT(line, 0) << c.at;
  try {
    config::load_case(path);
    FAIL() << "no error for " << c.name;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.key(), c.key) << msg;
    EXPECT_EQ(e.line(), line) << msg;
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(msg.find(path + ":" + std::to_string(line) + ": key '" + c.key + "'"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << msg;
  }
}

const std::string kBox = "[mesh]\nkind = \"box\"\ncells = [2, 2, 2]\nupper = [1, 1, 1]\n";
const std::string kTube = "[mesh]\nkind = \"tube\"\nprofile = [[0, 1], [1, 0.5], [2, 1]]\n";

INSTANTIATE_TEST_SUITE_P(
    Schema, MeshErrors,
    ::testing::Values(
        // unknown keys and tables
        MeshError{"UnknownKeySuggested", kBox + "refinments = 2\n", "mesh.refinments", "refinments",
                  "did you mean 'mesh.refinements'"},
        MeshError{"UnknownKeyListed", kBox + "zzzzzz = 1\n", "mesh.zzzzzz", "zzzzzz",
                  "known keys of [mesh]"},
        MeshError{"UnknownTopLevelTable", "[mesj]\nkind = \"box\"\n", "mesj", "[mesj]",
                  "did you mean 'mesh'"},
        MeshError{"KeyOfOtherKind", kBox + "n_ring = 3\n", "mesh.n_ring", "n_ring",
                  "not used by a mesh of kind 'box'"},
        MeshError{"FileInTube", kTube + "file = \"a.msh\"\n", "mesh.file", "file = \"a.msh",
                  "not used by a mesh of kind 'tube'"},
        // unknown choice and missing keys (at the line of [mesh])
        MeshError{"UnknownKind", "[mesh]\nkind = \"bxo\"\n", "mesh.kind", "kind",
                  "unknown value 'bxo'; allowed: 'box', 'tube', 'dfg_channel', 'gmsh' (did you "
                  "mean 'box'?)"},
        MeshError{"MissingKind", "[mesh]\ncells = [1, 1, 1]\n", "mesh.kind", "[mesh]",
                  "missing required key"},
        MeshError{"MissingUpper", "[mesh]\nkind = \"box\"\ncells = [1, 1, 1]\n", "mesh.upper",
                  "[mesh]", "missing required key"},
        MeshError{"MissingCells", "[mesh]\nkind = \"box\"\nupper = [1, 1, 1]\n", "mesh.cells",
                  "[mesh]", "missing required key"},
        MeshError{"MissingProfile", "[mesh]\nkind = \"tube\"\n", "mesh.profile", "[mesh]",
                  "profile_file"},
        MeshError{"MissingGmshFileKey", "[mesh]\nkind = \"gmsh\"\n", "mesh.file", "[mesh]",
                  "missing required key"},
        // wrong types
        MeshError{"CellsString", "[mesh]\nkind = \"box\"\ncells = \"many\"\nupper = [1, 1, 1]\n",
                  "mesh.cells", "cells", "expected an array of integers, got a string"},
        MeshError{"CellsFloat", "[mesh]\nkind = \"box\"\ncells = [2, 2.5, 2]\nupper = [1, 1, 1]\n",
                  "mesh.cells[1]", "cells", "expected an integer, got a float"},
        MeshError{"RefinementsFloat", kBox + "refinements = 1.5\n", "mesh.refinements",
                  "refinements", "expected an integer, got a float"},
        MeshError{"UpperTwoNumbers", "[mesh]\nkind = \"box\"\ncells = [2, 2, 2]\nupper = [1, 1]\n",
                  "mesh.upper", "upper", "expected an array of 3 numbers"},
        MeshError{"FileNotString", "[mesh]\nkind = \"gmsh\"\nfile = 3\n", "mesh.file", "file",
                  "expected a string, got an integer"},
        MeshError{"SquareFractionString", kTube + "square_fraction = \"half\"\n",
                  "mesh.square_fraction", "square_fraction", "expected a number, got a string"},
        MeshError{"ProfileRowTriple", "[mesh]\nkind = \"tube\"\nprofile = [[0, 1, 2], [1, 1]]\n",
                  "mesh.profile[0]", "profile", "expected a pair of numbers"},
        MeshError{"SideNamesNumbers", kBox + "side_names = [1, 2, 3, 4, 5, 6]\n",
                  "mesh.side_names[0]", "side_names", "expected a non-empty string"},
        // non-physical values
        MeshError{"ZeroCells", "[mesh]\nkind = \"box\"\ncells = [0, 2, 2]\nupper = [1, 1, 1]\n",
                  "mesh.cells", "cells", "component 0 must be in [1, 1048576] (got 0)"},
        MeshError{"TwoCells", "[mesh]\nkind = \"box\"\ncells = [2, 2]\nupper = [1, 1, 1]\n",
                  "mesh.cells", "cells", "expected 3 integers [nx, ny, nz], got 2"},
        MeshError{"UpperBelowLower", kBox + "lower = [0, 2, 0]\n", "mesh.upper", "upper",
                  "component 1 (1) must be > lower's (2)"},
        MeshError{"NegativeRefinements", kBox + "refinements = -1\n", "mesh.refinements",
                  "refinements", "must be in [0, 9] (got -1)"},
        MeshError{"TooManyElements",
                  "[mesh]\nkind = \"box\"\ncells = [200, 200, 200]\nupper = [1, 1, 1]\n"
                  "refinements = 3\n",
                  "mesh.refinements", "refinements", "more than the 536870912"},
        MeshError{"SquareFractionTooLarge", kTube + "square_fraction = 0.7\n",
                  "mesh.square_fraction", "square_fraction", "must be in (0, 0.7) (got 0.7)"},
        MeshError{"ProfileZeroRadius", "[mesh]\nkind = \"tube\"\nprofile = [[0, 1], [1, 0]]\n",
                  "mesh.profile", "profile", "radius r of point 1 must be > 0 (got 0)"},
        MeshError{"ProfileZBackwards",
                  "[mesh]\nkind = \"tube\"\nprofile = [[0, 1], [2, 1], [1, 1]]\n", "mesh.profile",
                  "profile", "point 2 has z = 1 after 2"},
        MeshError{"ProfileOnePoint", "[mesh]\nkind = \"tube\"\nprofile = [[0, 1]]\n",
                  "mesh.profile", "profile", "needs at least two [z, r] points, got 1"},
        MeshError{"AxialBelowSegments", kTube + "n_axial = 1\n", "mesh.n_axial", "n_axial",
                  "at least the number of profile segments (2)"},
        MeshError{"ZeroRing", "[mesh]\nkind = \"dfg_channel\"\nn_ring = 0\n", "mesh.n_ring",
                  "n_ring", "must be in [1, 1048576] (got 0)"},
        // inconsistent entries
        MeshError{"ProfileAndFile", kTube + "profile_file = \"p.csv\"\n", "mesh.profile_file",
                  "profile_file", "either as profile (line 6) or as profile_file, not both"},
        MeshError{"FiveSideNames", kBox + "side_names = [\"a\", \"b\", \"c\", \"d\", \"e\"]\n",
                  "mesh.side_names", "side_names", "expected 6 names"},
        MeshError{"BoundaryNameTwice", kBox + "boundary_names = [\"wall\", \"wall\"]\n",
                  "mesh.boundary_names", "boundary_names", "'wall' is listed twice"},
        MeshError{"NoBoundaryNames", kBox + "boundary_names = []\n", "mesh.boundary_names",
                  "boundary_names", "must list at least one name"}),
    [](const auto& param_info) { return param_info.param.name; });

TEST(MeshSchema, ProfileCsvErrorsNameTheCsvRowAndTheKey) {
  const std::string d = dir("csv_errors");
  const std::string text = kRun + "[mesh]\nkind = \"tube\"\nprofile_file = \"p.csv\"\n";
  write(d + "/case.toml", text);
  const std::string csv = (fs::path(d) / "p.csv").lexically_normal().string();
  struct Row {
    std::string content;
    int line;
    std::string fragment;
  };
  for (const Row& r : {Row{"z,r\n0,1\n# comment\n1,abc\n", 4, "got '1,abc'"},
                       Row{"0,1\n1,2,3\n", 2, "got '1,2,3'"},
                       Row{"\n0,1\n1,-1\n", 3, "radius r of point 1 must be > 0"},
                       Row{"0,1\n0,2\n", 2, "z must increase strictly"},
                       Row{"z,r\n0,1\n", 2, "needs at least two [z, r] points, got 1"}}) {
    write(d + "/p.csv", r.content);
    try {
      config::load_case(d + "/case.toml");
      ADD_FAILURE() << "no error for " << r.content;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), csv) << e.what();
      EXPECT_EQ(e.line(), r.line) << e.what();
      EXPECT_EQ(e.key(), "mesh.profile_file") << e.what();
      EXPECT_NE(std::string(e.what()).find(r.fragment), std::string::npos) << e.what();
    }
  }
  fs::remove(d + "/p.csv");
  try {
    config::load_case(d + "/case.toml");
    ADD_FAILURE() << "no error for a missing CSV file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), d + "/case.toml");
    EXPECT_EQ(e.line(), line_containing(text, "profile_file"));
    EXPECT_EQ(e.key(), "mesh.profile_file");
    EXPECT_NE(std::string(e.what()).find("cannot open the profile file"), std::string::npos);
  }
}

TEST(MeshSchema, MeshThatIsNotATableNamesTheKey) {
  try {
    config::parse_case("mesh = 3\n" + kRun, "scalar.toml");
    FAIL() << "mesh = 3 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "mesh");
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(std::string(e.what()).find("expected a table [mesh], got an integer"),
              std::string::npos)
        << e.what();
  }
}

TEST(MeshSchema, OmittedKeysGetTheDocumentedDefaults) {
  const config::CaseParams box = config::parse_case(kRun + kBox, "box.toml");
  ASSERT_TRUE(box.mesh.has_value());
  EXPECT_FALSE(box.has_dem);
  const MeshParams& b = *box.mesh;
  EXPECT_EQ(b.kind, MeshKind::box);
  EXPECT_EQ(b.refinements, 0);
  EXPECT_TRUE(b.boundary_names.empty());
  EXPECT_EQ(b.box.cells, (std::array<int, 3>{2, 2, 2}));
  EXPECT_EQ(b.box.lower, (core::Vec3{0, 0, 0}));
  EXPECT_EQ(b.box.upper, (core::Vec3{1, 1, 1}));
  EXPECT_EQ(b.box.side_names,
            (std::array<std::string, 6>{"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"}));
  EXPECT_EQ(box.line_of("mesh.cells"), 6);
  EXPECT_EQ(box.line_of("mesh"), 4);

  // One side name stands for all six.
  const config::CaseParams closed =
      config::parse_case(kRun + kBox + "side_names = [\"wall\"]\n", "closed.toml");
  EXPECT_EQ(closed.mesh->box.side_names,
            (std::array<std::string, 6>{"wall", "wall", "wall", "wall", "wall", "wall"}));

  const config::TubeMeshParams t = config::parse_case(kRun + kTube, "t.toml").mesh->tube;
  EXPECT_EQ(t.profile.size(), 3u);
  EXPECT_TRUE(t.profile_file.empty());
  EXPECT_EQ(t.n_square, 2);
  EXPECT_EQ(t.n_radial, 2);
  EXPECT_EQ(t.n_axial, 4);
  EXPECT_EQ(t.square_fraction, 0.35);
  // n_axial defaults to the number of segments when that exceeds 4.
  const config::TubeMeshParams t6 =
      config::parse_case(kRun +
                             "[mesh]\nkind = \"tube\"\nprofile = [[0, 1], [1, 1], [2, 1], "
                             "[3, 1], [4, 1], [5, 1], [6, 1]]\n",
                         "t6.toml")
          .mesh->tube;
  EXPECT_EQ(t6.n_axial, 6);

  const config::DfgMeshParams f =
      config::parse_case(kRun + "[mesh]\nkind = \"dfg_channel\"\n", "d.toml").mesh->dfg;
  const mesh::DfgSpec spec;  // the generator's defaults are the schema's
  EXPECT_EQ(f.n_ring, spec.n_ring);
  EXPECT_EQ(f.n_radial, spec.n_radial);
  EXPECT_EQ(f.n_upstream, spec.n_upstream);
  EXPECT_EQ(f.n_downstream, spec.n_downstream);
  EXPECT_EQ(f.n_z, spec.n_z);
  EXPECT_EQ(f.n_ring, 4);
  EXPECT_EQ(f.n_downstream, 12);
  const mesh::TubeSpec tube_spec;
  EXPECT_EQ(t.n_square, tube_spec.n_square);
  EXPECT_EQ(t.n_radial, tube_spec.n_radial);
  EXPECT_EQ(t.square_fraction, tube_spec.square_fraction);
}

TEST(MeshSchema, DemIsOptionalOnlyWithAMesh) {
  // Without [mesh] a missing [dem] is the same error as before the mesh existed.
  try {
    config::parse_case(kRun, "nodem.toml");
    FAIL() << "a case without [dem] and [mesh] was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "dem.dt") << e.what();
    EXPECT_NE(std::string(e.what()).find("table [dem] is absent"), std::string::npos);
  }
  // With both, both are read and the DEM cross-checks still apply.
  const std::string dem =
      "[dem]\ndt = 1e-5\ndomain_min = [0, 0, 0]\ndomain_max = [1, 1, 1]\n"
      "[[dem.materials]]\nname = \"m\"\nyoungs_modulus = 1e7\ndensity = 1000\n"
      "tangential_stiffness = 1\nrolling_stiffness = 1\n"
      "[[dem.fill]]\nregion_min = [0, 0, 0]\nregion_max = [1, 1, 1]\ncount = 1\n"
      "radius = 0.1\nmaterial = \"m\"\n";
  const config::CaseParams both = config::parse_case(kRun + dem + kBox, "both.toml");
  EXPECT_TRUE(both.has_dem);
  ASSERT_TRUE(both.mesh.has_value());
  EXPECT_EQ(both.dem.dt, 1e-5);
  const config::CaseParams dem_only = config::parse_case(kRun + dem, "dem.toml");
  EXPECT_TRUE(dem_only.has_dem);
  EXPECT_FALSE(dem_only.mesh.has_value());
  try {
    config::parse_case("[run]\nt_end = 1e-6\n" + dem + kBox, "short.toml");
    FAIL() << "t_end < dt accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "run.t_end");
  }
}

void expect_same(const MeshParams& a, const MeshParams& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.refinements, b.refinements);
  EXPECT_EQ(a.boundary_names, b.boundary_names);
  EXPECT_EQ(a.box.cells, b.box.cells);
  EXPECT_EQ(a.box.lower, b.box.lower);
  EXPECT_EQ(a.box.upper, b.box.upper);
  EXPECT_EQ(a.box.side_names, b.box.side_names);
  EXPECT_EQ(a.tube.profile, b.tube.profile);
  EXPECT_EQ(a.tube.n_square, b.tube.n_square);
  EXPECT_EQ(a.tube.n_radial, b.tube.n_radial);
  EXPECT_EQ(a.tube.n_axial, b.tube.n_axial);
  EXPECT_EQ(a.tube.square_fraction, b.tube.square_fraction);
  EXPECT_EQ(a.dfg.n_ring, b.dfg.n_ring);
  EXPECT_EQ(a.dfg.n_radial, b.dfg.n_radial);
  EXPECT_EQ(a.dfg.n_upstream, b.dfg.n_upstream);
  EXPECT_EQ(a.dfg.n_downstream, b.dfg.n_downstream);
  EXPECT_EQ(a.dfg.n_z, b.dfg.n_z);
}

TEST(MeshSchema, EffectiveConfigRoundTripsEveryKindFromAnotherFolder) {
  const std::string src = dir("rt_source"), copy = dir("rt_copy");
  // Numbers that need all 17 digits, every key with a non-default value.
  write(src + "/profile.csv", "# meridian\nz, r\n0.1, 0.30000000000000004\n1.5, 0.25\n2, 0.3\n");
  write(src + "/m.msh", "not read by the schema\n");
  const std::vector<std::string> tables = {
      "[mesh]\nkind = \"box\"\ncells = [3, 1, 7]\nlower = [-0.1, 0.2, 1e-3]\n"
      "upper = [0.30000000000000004, 1, 2.5]\n"
      "side_names = [\"in\", \"out\", \"w\", \"w\", \"bottom \\\"b\\\"\", \"w\"]\n"
      "refinements = 2\nboundary_names = [\"w\", \"in\", \"out\", \"bottom \\\"b\\\"\"]\n",
      "[mesh]\nkind = \"tube\"\nprofile = [[0, 0.5], [1, 0.5], [1.5, 0.25], [2.5, 0.25]]\n"
      "n_square = 3\nn_radial = 4\nn_axial = 7\nsquare_fraction = 0.45\nrefinements = 1\n",
      "[mesh]\nkind = \"tube\"\nprofile_file = \"profile.csv\"\nn_axial = 5\n",
      "[mesh]\nkind = \"dfg_channel\"\nn_ring = 2\nn_radial = 5\nn_upstream = 6\n"
      "n_downstream = 7\nn_z = 8\nrefinements = 3\n",
      "[mesh]\nkind = \"gmsh\"\nfile = \"m.msh\"\nboundary_names = [\"wall\"]\n"};
  for (const std::string& t : tables) {
    write(src + "/case.toml", kRun + t);
    const config::CaseParams a = config::load_case(src + "/case.toml");
    const std::string text = config::effective_config_toml(a);
    EXPECT_EQ(text.find("[dem"), std::string::npos) << text;  // fluid-only: no [dem] written
    write(copy + "/effective.toml", text);
    const config::CaseParams b = config::load_case(copy + "/effective.toml");
    ASSERT_TRUE(b.mesh.has_value()) << text;
    EXPECT_FALSE(b.has_dem);
    expect_same(*a.mesh, *b.mesh);
    EXPECT_EQ(without_comments(config::effective_config_toml(b)), without_comments(text));
    if (a.mesh->kind == MeshKind::gmsh) {
      // Written absolute: the file is found from the copy's folder.
      EXPECT_TRUE(fs::path(b.mesh->gmsh.file).is_absolute()) << b.mesh->gmsh.file;
      EXPECT_TRUE(fs::equivalent(b.mesh->gmsh.file, src + "/m.msh"));
    }
    if (!a.mesh->tube.profile_file.empty()) {
      // Read from the CSV file and written inline, the file named in a comment.
      EXPECT_EQ(a.mesh->tube.profile,
                (std::vector<std::array<double, 2>>{{0.1, 0.1 + 0.2}, {1.5, 0.25}, {2, 0.3}}));
      EXPECT_NE(text.find("# profile read from "), std::string::npos);
      EXPECT_TRUE(b.mesh->tube.profile_file.empty());
    }
  }
}

TEST(MeshSchema, CoarseElementCountsAreThoseOfTheGenerators) {
  MeshParams m;
  m.kind = MeshKind::box;
  m.box.cells = {3, 4, 5};
  EXPECT_EQ(config::schema::coarse_element_count(m), 60);
  EXPECT_EQ(mesh::make_box(3, 4, 5, {0, 0, 0}, {1, 1, 1}).coarse.num_elements(), 60);

  m.kind = MeshKind::tube;
  m.tube.n_square = 3;
  m.tube.n_radial = 2;
  m.tube.n_axial = 5;
  mesh::TubeSpec ts;
  ts.profile = {{0, 1}, {1, 0.5}, {2, 1}};
  ts.n_square = 3;
  ts.n_radial = 2;
  ts.n_axial = 5;
  EXPECT_EQ(config::schema::coarse_element_count(m), (9 + 24) * 5);
  EXPECT_EQ(mesh::make_tube(ts).coarse.num_elements(), (9 + 24) * 5);

  m.kind = MeshKind::dfg_channel;
  EXPECT_EQ(config::schema::coarse_element_count(m), 560);  // dfg_channel_generator.hpp
  EXPECT_EQ(mesh::make_dfg_channel(mesh::DfgSpec{}).coarse.num_elements(), 560);
  m.dfg = {2, 3, 4, 5, 6};
  const mesh::DfgSpec ds{2, 3, 4, 5, 6};
  EXPECT_EQ(config::schema::coarse_element_count(m), (4 * 2 * 3 + 2 * (4 + 5)) * 6);
  EXPECT_EQ(mesh::make_dfg_channel(ds).coarse.num_elements(), (4 * 2 * 3 + 2 * (4 + 5)) * 6);

  m.kind = MeshKind::gmsh;
  EXPECT_EQ(config::schema::coarse_element_count(m), 0);  // unknown before reading the file
}

}  // namespace
