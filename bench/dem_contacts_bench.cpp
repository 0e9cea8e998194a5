/// Contact-force benchmark: DemSystem::compute_forces (every Verlet-list entry through the
/// contact model (P6)-(P21), then the fixed-order per-particle reduction and the wall contacts)
/// and one whole DemSystem::step on a settled, dense packing, with 1 and 2 OpenMP threads.
///
/// The packing is a case of the settling-packing benchmark (bench/dem_packing/, rendered by its
/// run.sh from case.toml.in with packing.csv): it is loaded with the normal case loader, then
/// advanced `--warmup` steps (default 1500) so that the gaps of the overlap-free start close
/// and the contacts carry real tangential and rolling history. Timed calls then see the dense
/// bed (about 2.2 particle-particle contacts per sphere).
///
///   dem_contacts_bench --case=PATH [--case=PATH ...] [--warmup=N] [benchmark flags]
///
/// Without --case nothing is registered (bench/run-all.sh passes the cases it has made).
/// compute_forces updates the history as a step would, so repeated calls on the same state keep
/// integrating the springs; the work per call is the same as in a step.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "config/case_schema.hpp"
#include "core/error.hpp"
#include "dem/dem_system.hpp"
#include "dem/particle_init.hpp"

namespace {

using tumble::dem::DemSystem;

struct Packing {
  std::string name;
  std::unique_ptr<DemSystem> system;
};

std::vector<Packing>& packings() {
  static std::vector<Packing> all;
  return all;
}

/// Particle-particle contacts per sphere of the last force evaluation.
double pair_contacts_per_particle(const DemSystem& s) {
  const auto& st = s.statistics();
  return static_cast<double>(st.contacts - st.wall_contacts) /
         static_cast<double>(s.particles().size());
}

void set_counters(benchmark::State& state, const DemSystem& s, int threads) {
  const double n = static_cast<double>(s.particles().size());
  state.counters["per_particle"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["contacts_per_particle"] = pair_contacts_per_particle(s);
  state.counters["list_entries_per_particle"] =
      static_cast<double>(s.statistics().pair_list_size) / n;
  state.counters["threads"] = threads;
}

void BM_ComputeForces(benchmark::State& state, DemSystem* s, int threads) {
  omp_set_num_threads(threads);
  for (auto _ : state) {
    s->compute_forces();
    benchmark::DoNotOptimize(s->particles().force.data());
  }
  set_counters(state, *s, threads);
}

void BM_Step(benchmark::State& state, DemSystem* s, int threads) {
  omp_set_num_threads(threads);
  for (auto _ : state) {
    s->step();
    benchmark::DoNotOptimize(s->particles().position.data());
  }
  set_counters(state, *s, threads);
}

/// Removes our own flags from argv (Google Benchmark rejects unknown ones).
void parse_own_flags(int& argc, char** argv, std::vector<std::string>& cases, long& warmup) {
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--case=", 0) == 0) {
      cases.push_back(a.substr(7));
    } else if (a.rfind("--warmup=", 0) == 0) {
      warmup = std::strtol(a.c_str() + 9, nullptr, 10);
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> cases;
  long warmup = 1500;
  parse_own_flags(argc, argv, cases, warmup);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (cases.empty()) {
    std::fprintf(stderr,
                 "dem_contacts_bench: no --case=PATH given, nothing to run (bench/run-all.sh "
                 "passes the cases of bench/dem_packing)\n");
    return 0;
  }
  try {
    for (const std::string& path : cases) {
      const tumble::config::CaseParams params = tumble::config::load_case(path);
      auto system = std::make_unique<DemSystem>(
          params.dem, tumble::dem::make_initial_particles(params.dem, params));
      for (long k = 0; k < warmup; ++k) system->step();
      const std::string name = std::to_string(system->particles().size());
      std::fprintf(stderr,
                   "%s: %zu spheres after %ld warm-up steps: %.3f contacts per sphere, "
                   "%zu list rebuilds\n",
                   path.c_str(), system->particles().size(), warmup,
                   pair_contacts_per_particle(*system), system->statistics().rebuilds);
      packings().push_back({name, std::move(system)});
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_contacts_bench: %s\n", e.what());
    return 2;
  }
  for (Packing& p : packings()) {
    for (int threads : {1, 2}) {
      const std::string suffix = "/n:" + p.name + "/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(("BM_ComputeForces" + suffix).c_str(), BM_ComputeForces,
                                   p.system.get(), threads)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark(("BM_Step" + suffix).c_str(), BM_Step, p.system.get(), threads)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
