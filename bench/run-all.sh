#!/usr/bin/env bash
# All of tumble's benchmarks, one at a time. Called by `make bench` after the build:
#   bash bench/run-all.sh BUILD_DIR [options of bench/dem_packing/run.sh]
# 1. the DEM settling-packing benchmark against LIGGGHTS 3.8 (bench/dem_packing/run.sh:
#    20,000 and 100,000 spheres, 1 and 2 threads / MPI processes; docs/performance.md);
# 2. every Google Benchmark micro-benchmark BUILD_DIR/bench/*_bench; dem_contacts_bench gets the
#    velocity-Verlet cases of step 1 (a packing per size);
# 3. one Navier-Stokes macro step of the ten Cate box at the seed size (bench/ns_step/run.sh,
#    1 and 2 threads);
# 4. the DFG 3D-1Z time to the steady state on levels 1-3 (bench/dfg/run.sh, one thread);
# 5. a window of fluid steps of the shipped ten Cate E4 case with the STREAM copy of the same
#    run (bench/ten_cate_e4/run.sh, 1 and 2 threads).
# Timings are only meaningful on an otherwise idle machine: every step waits (up to
# BENCH_WAIT_MINUTES, default 60) until the 1-minute load average is below BENCH_MAX_LOAD
# (default 1.2; 0 = do not wait). Results: BUILD_DIR/bench/results/ and
# BUILD_DIR/bench/dem_packing/results.md, BUILD_DIR/bench/ns_step_results/ and BUILD_DIR/bench/dfg/.
set -euo pipefail
build_dir=${1:?usage: run-all.sh BUILD_DIR [dem_packing options]}
shift
build_dir=$(cd "$build_dir" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
max_load=${BENCH_MAX_LOAD:-1.2}
wait_minutes=${BENCH_WAIT_MINUTES:-60}
out="$build_dir/bench/results"
mkdir -p "$out"

. "$here/wait_quiet.sh"

echo "### DEM settling-packing benchmark (tumble vs LIGGGHTS)"
bash "$here/dem_packing/run.sh" "$build_dir" --max-load "$max_load" \
  --wait-minutes "$wait_minutes" "$@"

shopt -s nullglob
for exe in "$build_dir"/bench/*_bench; do
  [ -x "$exe" ] || continue
  name=$(basename "$exe")
  args=(--benchmark_out="$out/$name.json" --benchmark_out_format=json)
  if [ "$name" = dem_contacts_bench ]; then
    cases=("$build_dir"/bench/dem_packing/*/tumble-velocity_verlet-1/case.toml)
    [ ${#cases[@]} -gt 0 ] || { echo "### $name: no packing cases, skipped"; continue; }
    for c in "${cases[@]}"; do args+=(--case="$c"); done
  fi
  wait_for_quiet
  echo "### $name (load $(cut -d' ' -f1 /proc/loadavg))"
  "$exe" "${args[@]}" 2>&1 | tee "$out/$name.txt"
done
echo "### Navier-Stokes macro step (ten Cate box, 80 x 80 x 128)"
MAX_LOAD="$max_load" WAIT_MINUTES="$wait_minutes" bash "$here/ns_step/run.sh" "$build_dir"
echo "### DFG 3D-1Z time to the steady state"
bash "$here/dfg/run.sh" "$build_dir" --max-load "$max_load" --wait-minutes "$wait_minutes"
echo "### ten Cate E4 as shipped: a window of fluid steps with the STREAM copy of the same run"
bash "$here/ten_cate_e4/run.sh" "$build_dir" --threads "1 2" --max-load "$max_load" \
  --wait-minutes "$wait_minutes"
echo "benchmark results: $out/, $build_dir/bench/dem_packing/results.md," \
  "$build_dir/bench/ns_step_results/, $build_dir/bench/dfg/ and $build_dir/bench/ten_cate_e4/"
