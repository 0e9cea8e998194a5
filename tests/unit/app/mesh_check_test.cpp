/// `tumble check` with a [mesh] (app/mesh_setup.hpp, docs/case-file.md "Mesh"): the example
/// cases of cases/mesh_examples/ exit 0 and report 8^l E_0 elements on level l, the box its
/// exact counts, areas, volume and Jacobians, the tube and the DFG channel volumes and areas
/// converging at second order to the closed forms; a Gmsh file works through the CLI. Invalid
/// meshes exit 2 naming the case file, the line and the key (mesh.file for a missing or
/// inverted Gmsh mesh, with the element's tag; mesh.refinements for a refinement that folds an
/// element; mesh.boundary_names for a part mismatch). A fluid-only `tumble run` exits 2 and
/// writes nothing; a DEM case with a [mesh] runs and keeps the mesh in its effective config.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using Result = tumble::test::CliResult;
using tumble::test::line_containing;
using tumble::test::listing;
using tumble::test::slurp;

const tumble::test::CliScratch cli("mesh_check");
const std::string kExamples = std::string(TUMBLE_SOURCE_DIR) + "/cases/mesh_examples";

/// One level of the report.
struct Level {
  long long elements = 0, faces = 0, vertices = 0;
  double volume = 0;
  std::map<std::string, std::pair<long long, double>> parts;  ///< name -> (faces, area)
  double min_det = 0, max_det = 0, min_scaled = 0, max_aspect = 0;
};

std::vector<Level> parse_report(const std::string& out) {
  static const std::regex level_re(
      R"(level (\d+): (\d+) elements \(volume ([-0-9.e+]+)\), (\d+) faces, (\d+) vertices)");
  static const std::regex part_re(R"(part '([^']*)' \(id \d+\): (\d+) faces, area ([-0-9.e+]+))");
  static const std::regex det_re(R"(det J[^:]*: min ([-0-9.e+]+) \(element \d+\), max )"
                                 R"(([-0-9.e+]+) \(element \d+\))");
  static const std::regex sj_re(R"(scaled Jacobian: min ([-0-9.e+]+) \(element \d+\))");
  static const std::regex ar_re(R"(aspect ratio[^:]*: max ([-0-9.e+]+) \(element \d+\))");
  std::vector<Level> levels;
  std::istringstream in(out);
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, level_re)) {
      EXPECT_EQ(std::stoul(m[1]), levels.size()) << line;
      Level l;
      l.elements = std::stoll(m[2]);
      l.volume = std::stod(m[3]);
      l.faces = std::stoll(m[4]);
      l.vertices = std::stoll(m[5]);
      levels.push_back(l);
    } else if (levels.empty()) {
      continue;
    } else if (std::regex_search(line, m, part_re)) {
      levels.back().parts[m[1]] = {std::stoll(m[2]), std::stod(m[3])};
    } else if (std::regex_search(line, m, det_re)) {
      levels.back().min_det = std::stod(m[1]);
      levels.back().max_det = std::stod(m[2]);
    } else if (std::regex_search(line, m, sj_re)) {
      levels.back().min_scaled = std::stod(m[1]);
    } else if (std::regex_search(line, m, ar_re)) {
      levels.back().max_aspect = std::stod(m[1]);
    }
  }
  return levels;
}

// The report prints 12 significant digits; sums of a few thousand exact face areas carry
// round-off ~1e-13 relative. 1e-11 is far below any discretisation effect.
constexpr double kPrinted = 1e-11;

TEST(MeshCheck, BoxExampleHasTheExactCountsAreasVolumeAndJacobians) {
  const Result r = cli.tumble("check box.toml", kExamples);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Level> levels = parse_report(r.out);
  ASSERT_EQ(levels.size(), 3u) << r.out;  // refinements = 2
  for (int l = 0; l < 3; ++l) {
    const Level& v = levels[l];
    const long long nx = 4 << l, ny = 2 << l, nz = 3 << l;  // cells [4, 2, 3], halved per level
    EXPECT_EQ(v.elements, 24LL << (3 * l));
    EXPECT_EQ(v.faces, (nx + 1) * ny * nz + nx * (ny + 1) * nz + nx * ny * (nz + 1));
    EXPECT_EQ(v.vertices, (nx + 1) * (ny + 1) * (nz + 1));
    EXPECT_NEAR(v.volume, 3.0, 3.0 * kPrinted);  // [0, 2] x [0, 1] x [0, 1.5]
    ASSERT_EQ(v.parts.size(), 3u) << r.out;
    EXPECT_EQ(v.parts.at("inflow").first, ny * nz);
    EXPECT_EQ(v.parts.at("outflow").first, ny * nz);
    EXPECT_EQ(v.parts.at("wall").first, 2 * (nx * nz + nx * ny));
    EXPECT_NEAR(v.parts.at("inflow").second, 1.5, 1.5 * kPrinted);  // 1 x 1.5
    EXPECT_NEAR(v.parts.at("outflow").second, 1.5, 1.5 * kPrinted);
    EXPECT_NEAR(v.parts.at("wall").second, 10.0, 10.0 * kPrinted);  // 2 (2 x 1.5) + 2 (2 x 1)
    // Cubes of edge h = 0.5 / 2^l: det J = (h/2)^3 everywhere, scaled Jacobian and aspect 1.
    const double h = 0.5 / (1 << l);
    EXPECT_NEAR(v.min_det, std::pow(h / 2, 3), 1e-5 * std::pow(h / 2, 3));  // 6 digits printed
    EXPECT_NEAR(v.max_det, std::pow(h / 2, 3), 1e-5 * std::pow(h / 2, 3));
    EXPECT_EQ(v.min_scaled, 1.0);
    EXPECT_EQ(v.max_aspect, 1.0);
  }
  EXPECT_NE(r.out.find("box.toml: case 'mesh_box' is valid"), std::string::npos) << r.out;
}

/// Errors e_l = |x_l - exact| halve twice per level at second order: e_l / e_{l+1} -> 4. The
/// coarse level is not yet asymptotic (measured 3.9-4.0), hence [3.5, 4.5].
void expect_second_order(const std::vector<double>& x, double exact, const std::string& what) {
  for (std::size_t l = 0; l + 1 < x.size(); ++l) {
    const double ratio = std::abs(x[l] - exact) / std::abs(x[l + 1] - exact);
    EXPECT_GT(ratio, 3.5) << what << " level " << l;
    EXPECT_LT(ratio, 4.5) << what << " level " << l;
  }
}

TEST(MeshCheck, TubeExampleCountsAndSecondOrderVolumeAndInflowArea) {
  const Result r = cli.tumble("check tube.toml", kExamples);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Level> levels = parse_report(r.out);
  ASSERT_EQ(levels.size(), 3u) << r.out;
  std::vector<double> volume, inflow;
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(levels[l].elements, 320LL << (3 * l));  // (2^2 + 4 x 2 x 2) x 16
    EXPECT_GT(levels[l].min_scaled, 0.5) << "O-grid: no degenerate element";
    volume.push_back(levels[l].volume);
    inflow.push_back(levels[l].parts.at("inflow").second);
    EXPECT_EQ(levels[l].parts.size(), 3u);
  }
  // Cylinders r = 0.5 (length 1, twice) and r = 0.25 (length 1), two cones 0.5 -> 0.25 of
  // length 0.5: V = pi (2 x 0.25 + 0.0625 + 2 x 0.5/3 (0.25 + 0.125 + 0.0625)).
  const double pi = std::numbers::pi;
  expect_second_order(volume, pi * (0.5 + 0.0625 + 2.0 * 0.5 / 3.0 * 0.4375), "volume");
  expect_second_order(inflow, pi * 0.25, "inflow area");
}

TEST(MeshCheck, DfgExampleCountsAndSecondOrderCylinderAreaAndVolume) {
  const Result r = cli.tumble("check dfg.toml", kExamples);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Level> levels = parse_report(r.out);
  ASSERT_EQ(levels.size(), 3u) << r.out;
  std::vector<double> cylinder, volume;
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(levels[l].elements, 560LL << (3 * l));  // (4 x 4 x 5 + 4 (3 + 12)) x 4
    // Planar inflow: exactly the 0.41 x 0.41 cross-section.
    EXPECT_NEAR(levels[l].parts.at("inflow").second, 0.41 * 0.41, 0.1681 * kPrinted);
    cylinder.push_back(levels[l].parts.at("cylinder").second);
    volume.push_back(levels[l].volume);
  }
  const double pi = std::numbers::pi, r_cyl = 0.05, h = 0.41;
  expect_second_order(cylinder, 2 * pi * r_cyl * h, "cylinder area");
  expect_second_order(volume, 2.5 * h * h - pi * r_cyl * r_cyl * h, "volume");
}

TEST(MeshCheck, GmshFileThroughTheCli) {
  const std::string msh = std::string(TUMBLE_SOURCE_DIR) + "/tests/data/mesh/gmsh_box_22.msh";
  const std::string dir = cli.make_case(
      "gmsh_ok", "[run]\nt_end = 1\n[mesh]\nkind = \"gmsh\"\nfile = \"" + msh +
                     "\"\nrefinements = 1\nboundary_names = [\"top\", \"sides\", \"bottom\"]\n");
  const Result r = cli.tumble("check case.toml", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Level> levels = parse_report(r.out);
  ASSERT_EQ(levels.size(), 2u) << r.out;
  for (int l = 0; l < 2; ++l) {
    EXPECT_EQ(levels[l].elements, 24LL << (3 * l));  // 4 x 3 x 2 hexahedra (gmsh_box.geo)
    EXPECT_NEAR(levels[l].parts.at("bottom").second, 2.0, 2.0 * kPrinted);  // 2 x 1
    EXPECT_NEAR(levels[l].parts.at("top").second, 2.0, 2.0 * kPrinted);
    EXPECT_NEAR(levels[l].parts.at("sides").second, 9.0, 9.0 * kPrinted);  // 2 (2 + 1) 1.5
    EXPECT_NEAR(levels[l].volume, 3.0, 3.0 * kPrinted);
  }
}

/// Two unit hexahedra along x (tags 11, 12); node 12, the corner (2, 1, 1) of hexahedron 12
/// only, is pushed through the element to (1.2, 0.2, 0.2): det J < 0 at that vertex and > 0 at
/// the opposite one, so neither the given nor the mirrored node order is valid.
const std::string kInvertedMsh = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
2
2 1 "wall"
3 2 "fluid"
$EndPhysicalNames
$Nodes
12
1 0 0 0
2 1 0 0
3 2 0 0
4 0 1 0
5 1 1 0
6 2 1 0
7 0 0 1
8 1 0 1
9 2 0 1
10 0 1 1
11 1 1 1
12 1.2 0.2 0.2
$EndNodes
$Elements
12
1 3 2 1 1 1 4 10 7
2 3 2 1 1 3 6 12 9
3 3 2 1 1 1 2 8 7
4 3 2 1 1 2 3 9 8
5 3 2 1 1 4 5 11 10
6 3 2 1 1 5 6 12 11
7 3 2 1 1 1 2 5 4
8 3 2 1 1 2 3 6 5
9 3 2 1 1 7 8 11 10
10 3 2 1 1 8 9 12 11
11 5 2 2 1 1 2 5 4 7 8 11 10
12 5 2 2 1 2 3 6 5 8 9 12 11
$EndElements
)";

TEST(MeshCheck, InvertedGmshElementIsExitTwoNamingTheElementAndTheKey) {
  const std::string text = "[run]\nt_end = 1\n\n[mesh]\nkind = \"gmsh\"\nfile = \"inverted.msh\"\n";
  const std::string dir = cli.make_case("gmsh_inverted", text, {{"inverted.msh", kInvertedMsh}});
  const auto before = listing(dir);
  const Result r = cli.tumble("check case.toml", dir);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  const std::string where =
      "case.toml:" + std::to_string(line_containing(text, "file =")) + ": key 'mesh.file'";
  EXPECT_NE(r.err.find(where), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hexahedron 12 (nodes 2 3 6 5 8 9 12 11) is inverted or degenerate"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("inverted.msh:"), std::string::npos) << r.err;  // the reader's file:line
  EXPECT_EQ(listing(dir), before);

  // The same file with node 12 at its place (2, 1, 1) is valid: the fixture only fails there.
  std::string fixed = kInvertedMsh;
  fixed.replace(fixed.find("12 1.2 0.2 0.2"), 14, "12 2 1 1");
  const std::string ok = cli.make_case("gmsh_fixed", text, {{"inverted.msh", fixed}});
  const Result g = cli.tumble("check case.toml", ok);
  EXPECT_EQ(g.status, 0) << g.err;
  EXPECT_NE(g.out.find("level 0: 2 elements (volume 2)"), std::string::npos) << g.out;
}

TEST(MeshCheck, MissingGmshFileIsExitTwoNamingTheKeyAndLine) {
  const std::string text =
      "[run]\nt_end = 1\n\n# a user mesh\n[mesh]\nkind = \"gmsh\"\nrefinements = 1\n"
      "file = \"meshes/nothere.msh\"\n";
  const std::string dir = cli.make_case("gmsh_missing", text);
  for (const char* cmd : {"check case.toml", "run case.toml"}) {
    const Result r = cli.tumble(cmd, dir);
    EXPECT_EQ(r.status, 2) << cmd;
    EXPECT_TRUE(r.out.empty()) << r.out;
    if (std::string(cmd) == "check case.toml") {
      EXPECT_NE(r.err.find("case.toml:8: key 'mesh.file': cannot open the Gmsh mesh file"),
                std::string::npos)
          << r.err;
      EXPECT_NE(r.err.find("nothere.msh"), std::string::npos) << r.err;
    }
  }
}

TEST(MeshCheck, FoldingRefinementNamesTheRefinementsKeyAndLevel) {
  // One element per quarter cylinder: the coarse cylinder is a square, and the first
  // refinement's projection (sagitta 0.29 R = 0.0146) exceeds the first of six geometric ring
  // layers (about 0.013 thick), folding it (dfg_channel_generator.hpp).
  const std::string text =
      "[run]\nt_end = 1\n[mesh]\nkind = \"dfg_channel\"\nn_ring = 1\n"
      "n_radial = 6\nrefinements = 1\n";
  const std::string dir = cli.make_case("dfg_fold", text);
  const Result r = cli.tumble("check case.toml", dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("case.toml:7: key 'mesh.refinements': refinement to level 1"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("is inverted"), std::string::npos) << r.err;
  // Without the refinement the coarse mesh itself is valid.
  std::ofstream(dir + "/case.toml") << text.substr(0, text.find("refinements"));
  EXPECT_EQ(cli.tumble("check case.toml", dir).status, 0);
}

TEST(MeshCheck, BoundaryNamesMustMatchTheMeshParts) {
  const std::string text =
      "[run]\nt_end = 1\n[mesh]\nkind = \"tube\"\nprofile = [[0, 1], [2, 1]]\n"
      "boundary_names = [\"inflow\", \"outlet\"]\n";
  const std::string dir = cli.make_case("names", text);
  const Result r = cli.tumble("check case.toml", dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("case.toml:6: key 'mesh.boundary_names': the mesh's boundary parts are "
                       "'inflow', 'outflow', 'wall'; missing: 'outlet'; not listed: 'outflow', "
                       "'wall'"),
            std::string::npos)
      << r.err;
}

// A mesh-only case (no [dem], no [fluid]) has nothing to run: exit 2 naming the [mesh] line.
TEST(MeshCheck, MeshOnlyRunIsRefusedAndWritesNothing) {
  const std::string dir = cli.make_case("fluid_only", slurp(kExamples + "/box.toml"));
  const auto before = listing(dir);
  for (const char* cmd : {"run case.toml", "run case.toml -o res --threads 1"}) {
    const Result r = cli.tumble(cmd, dir);
    EXPECT_EQ(r.status, 2) << cmd;
    EXPECT_NE(r.err.find("nothing to run"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("case.toml:8:"), std::string::npos) << r.err;  // the [mesh] line
    EXPECT_TRUE(r.out.empty());
    EXPECT_EQ(listing(dir), before) << cmd;
  }
}

const std::string kDemWithMesh = R"([run]
name = "dem_mesh"
t_end = 0.001
[dem]
dt = 1e-5
domain_min = [0, 0, 0]
domain_max = [1, 1, 1]
[[dem.materials]]
name = "glass"
youngs_modulus = 1e7
density = 2500
tangential_stiffness = 1e3
rolling_stiffness = 1e-6
[[dem.fill]]
kind = "lattice"
region_min = [0.1, 0.1, 0.1]
region_max = [0.9, 0.9, 0.9]
count = 27
radius = 0.01
material = "glass"
[mesh]
kind = "box"
cells = [2, 2, 2]
upper = [1, 1, 1]
side_names = ["wall"]
refinements = 1
)";

TEST(MeshCheck, DemCaseWithAMeshChecksRunsAndKeepsTheMeshInItsEffectiveConfig) {
  const std::string dir = cli.make_case("dem_mesh", kDemWithMesh);
  const Result c = cli.tumble("check case.toml", dir);
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("particles: 27"), std::string::npos) << c.out;
  const std::vector<Level> levels = parse_report(c.out);
  ASSERT_EQ(levels.size(), 2u) << c.out;
  EXPECT_EQ(levels[1].elements, 64);
  EXPECT_NEAR(levels[1].parts.at("wall").second, 6.0, 6.0 * kPrinted);  // closed unit box

  const Result r = cli.tumble("run case.toml -o res --threads 1 --quiet", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string effective = slurp(dir + "/res/case.effective.toml");
  EXPECT_NE(effective.find("[mesh]"), std::string::npos) << effective;
  EXPECT_NE(effective.find("[dem]"), std::string::npos) << effective;
  const Result again = cli.tumble("check res/case.effective.toml", dir);
  ASSERT_EQ(again.status, 0) << again.err;
  // The same report (the first line names the file).
  EXPECT_EQ(again.out.substr(again.out.find('\n')), c.out.substr(c.out.find('\n')));
}

}  // namespace
