/// The tumble executable on good and bad input: `check` of a valid case exits 0 with a summary;
/// every invalid case file, particle file or command line exits with status 2, prints the
/// error (file:line: key 'path') on stderr and writes nothing (the case folder is unchanged and
/// no output folder appears); `info` reports version, build type, threads and features.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using Result = tumble::test::CliResult;
using tumble::test::listing;
using tumble::test::replace_once;
using tumble::test::slurp;

const tumble::test::CliScratch cli("cli");

const std::string kValid = R"([run]
name = "cli"
t_end = 0.001
[output]
directory = "out"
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
[[dem.walls]]
name = "floor"
kind = "plane"
material = "glass"
point = [0, 0, 0]
normal = [0, 0, 1]
[[dem.fill]]
kind = "lattice"
region_min = [0.1, 0.1, 0.1]
region_max = [0.9, 0.9, 0.9]
count = 27
radius = 0.01
material = "glass"
)";

TEST(CliCheck, ValidCaseExitsZeroWithSummaryAndWritesNothing) {
  const std::string dir = cli.make_case("valid", kValid);
  const auto before = listing(dir);
  const Result r = cli.tumble("check case.toml", dir);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("particles: 27"), std::string::npos) << r.out;
  // The settings come from the key tables (config::settings_summary): the wall as given.
  EXPECT_NE(r.out.find("[[dem.walls]] name = \"floor\", kind = \"plane\", material = \"glass\""),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("100 steps"), std::string::npos) << r.out;  // 0.001 / 1e-5
  EXPECT_EQ(listing(dir), before);
}

struct BadCase {
  std::string name, from, to, csv;
  std::string where;  ///< expected "file:line: key 'path'" fragment (file relative to the case)
};

/// Short test names in ctest's listing (instead of a byte dump of the parameter).
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class CliBadCase : public ::testing::TestWithParam<BadCase> {};

TEST_P(CliBadCase, CheckAndRunExitTwoAndWriteNothing) {
  const BadCase& c = GetParam();
  tumble::test::CaseFiles files;
  if (!c.csv.empty()) files["particles.csv"] = c.csv;
  const std::string dir = cli.make_case("bad_" + c.name, replace_once(kValid, c.from, c.to), files);
  const auto before = listing(dir);
  for (const char* cmd : {"check case.toml", "run case.toml", "run case.toml -o res"}) {
    const Result r = cli.tumble(cmd, dir);
    EXPECT_EQ(r.status, 2) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find(c.where), std::string::npos) << cmd << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(listing(dir), before) << cmd;  // no "out" or "res" folder, no file
  }
}

const std::string kCsvHeader = "x,y,z,radius,vx,vy,vz,wx,wy,wz,material\n";
const std::string kFill =
    "[[dem.fill]]\nkind = \"lattice\"\nregion_min = [0.1, 0.1, 0.1]\n"
    "region_max = [0.9, 0.9, 0.9]\ncount = 27\nradius = 0.01\nmaterial = \"glass\"\n";

INSTANTIATE_TEST_SUITE_P(
    Cli, CliBadCase,
    ::testing::Values(
        BadCase{"UnknownKey", "density = 2500", "density = 2500\ndensty = 1", "",
                "case.toml:14: key 'dem.materials[0].densty': unknown key"},
        BadCase{"MissingKey", "t_end = 0.001\n", "", "", "case.toml:1: key 'run.t_end'"},
        BadCase{"WrongType", "dt = 1e-5", "dt = \"small\"", "", "case.toml:7: key 'dem.dt'"},
        BadCase{"NonPhysical", "radius = 0.01", "radius = -0.01", "",
                "case.toml:27: key 'dem.fill[0].radius': must be > 0"},
        BadCase{"Syntax", "dt = 1e-5", "dt = = 1e-5", "", "case.toml:7: TOML syntax error"},
        BadCase{"OverlappingCsvRows", kFill, "[dem.particles]\nfile = \"particles.csv\"\n",
                kCsvHeader + "0.5,0.5,0.5,0.01,0,0,0,0,0,0,glass\n" +
                    "0.5,0.5,0.51,0.01,0,0,0,0,0,0,glass\n",
                "particles.csv:3: particle 1 overlaps particle 0"},
        BadCase{"CsvOutsideDomain", kFill, "[dem.particles]\nfile = \"particles.csv\"\n",
                kCsvHeader + "0.5,0.5,1.0,0.01,0,0,0,0,0,0,glass\n",
                "particles.csv:2: particle 0 at"},
        BadCase{"FillTooFull", "count = 27", "count = 1000000", "",
                "case.toml:26: key 'dem.fill[0].count'"}),
    [](const auto& param_info) { return param_info.param.name; });

TEST(CliRun, ValidRunWritesAnEffectiveConfigThatChecksAgain) {
  const std::string dir = cli.make_case("run_ok", kValid);
  const Result r = cli.tumble("run case.toml -o res --threads 1 --quiet", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir + "/res/case.effective.toml"));
  EXPECT_FALSE(fs::exists(dir + "/out"));  // -o overrides output.directory
  const Result c = cli.tumble("check res/case.effective.toml", dir);
  EXPECT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("particles: 27"), std::string::npos) << c.out;
}

TEST(CliCheck, MissingCaseFileExitsTwo) {
  const std::string dir = cli.make_case("missing", kValid);
  const Result r = cli.tumble("check nothere.toml", dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("nothere.toml: cannot open"), std::string::npos) << r.err;
}

TEST(CliRun, ThreadsBelowOneIsAnInputErrorAndWritesNothing) {
  const std::string dir = cli.make_case("threads", kValid);
  const auto before = listing(dir);
  for (const char* cmd : {"run case.toml --threads 0", "run case.toml --threads -3"}) {
    const Result r = cli.tumble(cmd, dir);
    EXPECT_EQ(r.status, 2) << cmd;
    EXPECT_NE(r.err.find("--threads must be >= 1"), std::string::npos) << r.err;
    EXPECT_EQ(listing(dir), before);
  }
}

TEST(CliUsage, BadCommandLinesExitTwo) {
  const std::string dir = cli.make_case("usage", kValid);
  EXPECT_EQ(cli.tumble("", dir).status, 2);                       // no subcommand
  EXPECT_EQ(cli.tumble("check", dir).status, 2);                  // CASE missing
  EXPECT_EQ(cli.tumble("frobnicate case.toml", dir).status, 2);   // unknown subcommand
  EXPECT_EQ(cli.tumble("run case.toml --bogus", dir).status, 2);  // unknown option
  EXPECT_EQ(cli.tumble("run case.toml --threads x", dir).status, 2);
  EXPECT_EQ(cli.tumble("--help", dir).status, 0);
}

TEST(CliInfo, ReportsVersionBuildThreadsAndFeatures) {
  const Result r = cli.tumble("info", std::string(TUMBLE_TEST_TMP));
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* s : {"tumble ", "build type: ", "threads: ", "features:", "openmp"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << " missing in\n" << r.out;
}

}  // namespace
