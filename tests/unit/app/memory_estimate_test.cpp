/// The memory guard (app/memory_estimate.hpp): the estimate sums the elements of every level
/// (e0 (1 + 8 + ... + 8^L)); a case beyond the machine's memory is refused naming the key; and
/// through the binary, a box just under the 32-bit index limit (5.1e8 elements, which passes
/// the index check) is refused by `check` and `run` with exit status 2 before anything large
/// is allocated (it died with a bare std::bad_alloc before the guard).
#include "app/memory_estimate.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "config/case_schema.hpp"
#include "core/error.hpp"
#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;

/// A fluid-only box case with the given cells and refinements (line 10: mesh.refinements).
std::string box(const std::string& cells, int refinements) {
  return "[run]\nname = \"big\"\nt_end = 1.0\n[output]\ndirectory = \"out\"\n[mesh]\n"
         "kind = \"box\"\ncells = [" +
         cells + "]\nupper = [1, 1, 1]\nrefinements = " + std::to_string(refinements) +
         "\n[fluid]\ndensity = 1.0\nviscosity = 1.0\n[fluid.time]\ndt = 0.1\n";
}

TEST(MemoryEstimate, SumsTheElementsOfEveryLevel) {
  const auto p = tumble::config::parse_case(box("2, 1, 5", 2), "big.toml");
  const tumble::app::MemoryEstimate e = tumble::app::estimate_memory(p, 10, 3);
  EXPECT_EQ(e.elements, 10 + 80 + 640);
  EXPECT_EQ(e.particles, 3);
  EXPECT_EQ(e.mesh_bytes, 730 * tumble::app::kBytesPerElement);
  EXPECT_EQ(tumble::app::coarse_elements(p), 10);
}

TEST(MemoryEstimate, TheSteadySchemeAddsItsKrylovVectors) {
  // 2 restart + 1 = 21 vectors of 10 doubles per finest element (640 of them).
  const auto p = tumble::config::parse_case(
      box("2, 1, 5", 2) + "scheme = \"steady\"\n[fluid.steady]\nrestart = 10\n", "steady.toml");
  const tumble::app::MemoryEstimate e = tumble::app::estimate_memory(p, 10, 0);
  EXPECT_EQ(e.mesh_bytes, 730 * tumble::app::kBytesPerElement + 21.0 * 80.0 * 640);
}

TEST(MemoryEstimate, ACaseBeyondTheMachineIsRefusedNamingTheKey) {
  const auto p = tumble::config::parse_case(box("2, 1, 5", 2), "big.toml");
  const tumble::app::MemoryEstimate e = tumble::app::estimate_memory(p, 10, 0);
  EXPECT_NO_THROW(tumble::app::check_memory(p, e, 1e12));
  try {
    tumble::app::check_memory(p, e, 1e6);  // a 1 MB machine
    ADD_FAILURE() << "not refused";
  } catch (const tumble::core::InputError& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("big.toml:10: key 'mesh.refinements': the case needs about"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("cannot run on this machine"), std::string::npos) << what;
  }
}

TEST(MemoryEstimate, AMeshJustUnderTheIndexLimitIsRefusedBeforeAllocating) {
  const std::string dir = std::string(TUMBLE_TEST_TMP) + "/memory_" + std::to_string(getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  // 5.12e8 elements, just under the 2^29 = 5.37e8 of the index check (faces ~ 3 x elements
  // must fit 32-bit indices): about 2 TB.
  std::ofstream(dir + "/case.toml") << box("800, 800, 800", 0);
  for (const char* cmd : {"check case.toml", "run case.toml"}) {
    const tumble::test::CliResult r = tumble::test::run_tumble(cmd, dir, dir + "_capture");
    EXPECT_EQ(r.status, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("key 'mesh': the case needs about"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out")) << "nothing written";
  }
}

}  // namespace
