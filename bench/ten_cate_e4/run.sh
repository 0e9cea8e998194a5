#!/usr/bin/env bash
# Ten Cate E4 at the seed's resolution (cases/ten_cate_e4/case.toml, 80 x 80 x 128 elements):
# a fixed window of fluid steps from rest, run by `tumble run` as a user runs it, with the
# seconds per step, the phase split of the step, the peak memory per unknown and, measured in
# the same run, the STREAM copy bandwidth (bench/spmv_bench, BM_StreamCopy) with the same
# thread count, so that the step time can be read against the hardware (issue 20).
#
#   bash bench/ten_cate_e4/run.sh BUILD_DIR [options]
#     --steps N          fluid steps of the window (default 10)
#     --from T           start the window at t = T s (a multiple of the 5 ms step), restarting
#                        from a checkpoint at T that the first use computes once from rest
#                        (BUILD_DIR/bench/ten_cate_e4/from_T/); default 0: from rest. The
#                        settling plateau, whose steps cost the most, is at T = 0.4 .. 1.0 s.
#     --threads "1 2"    thread counts, one run each (default "2")
#     --max-load L       wait until the 1-minute load average is below L before each run
#                        (default 1.2; 0 = do not wait)
#     --wait-minutes M   give up waiting after M minutes and run anyway (default 60)
#     --case FILE        a variant of the shipped case to run instead (same mesh and sphere;
#                        solver_variants.sh writes them); its results go to
#                        BUILD_DIR/bench/ten_cate_e4/<FILE's name>/. The --from start is the
#                        shared one, computed with the shipped case of its first use.
#
# The case is run as shipped except t_end (the window), no frames or checkpoints, and the
# output folder. Results: BUILD_DIR/bench/ten_cate_e4/t<threads>/ (the run folder, its log)
# and BUILD_DIR/bench/ten_cate_e4/results.md. Figures go to docs/performance.md.
set -euo pipefail

build_dir=$(cd "${1:?usage: run.sh BUILD_DIR [options]}" && pwd)
shift
steps=10
from=0
threads="2"
max_load=1.2
wait_minutes=60
variant=""
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --from) from=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --max-load) max_load=$2; shift 2 ;;
    --wait-minutes) wait_minutes=$2; shift 2 ;;
    --case) variant=$(cd "$(dirname "$2")" && pwd)/$(basename "$2"); shift 2 ;;
    *) echo "run.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
case "$steps" in ''|*[!0-9]*|0) echo "run.sh: --steps must be a positive integer" >&2; exit 2 ;; esac

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
tumble="$build_dir/tumble"
stream="$build_dir/bench/spmv_bench"
for exe in "$tumble" "$stream"; do
  [ -x "$exe" ] || { echo "run.sh: $exe not built (cmake --build $build_dir)" >&2; exit 1; }
done
source "$here/../wait_quiet.sh"
base="$build_dir/bench/ten_cate_e4"
shipped="$repo/cases/ten_cate_e4/case.toml"
source_case=$shipped
out=$base
if [ -n "$variant" ]; then
  [ -f "$variant" ] || { echo "run.sh: no case file $variant" >&2; exit 2; }
  source_case=$variant
  out="$base/$(basename "$variant" .toml)"
fi
mkdir -p "$out"

# A case (SOURCE: the shipped one or the variant) with another t_end and checkpoint interval,
# no frames, the sphere file absolute: make_case SOURCE FILE T_END CHECKPOINT_INTERVAL.
dt=$(sed -n 's/^dt = \([0-9.e-]*\).*/\1/p' "$source_case" | head -1)
make_case() {
  sed -e "s|^t_end = .*|t_end = $3|" \
      -e "s|^frame_interval = .*|frame_interval = 0.0|" \
      -e "s|^checkpoint_interval = .*|checkpoint_interval = $4|" \
      -e "s|^file = \"sphere.csv\"|file = \"$repo/cases/ten_cate_e4/sphere.csv\"|" \
      "$1" > "$2"
  grep -q "^t_end = $3" "$2" || { echo "run.sh: could not set t_end in $2" >&2; exit 1; }
}
from_steps=$(python3 -c "
n = round($from / $dt)
if n < 0 or abs(n * $dt - $from) > 1e-9: raise SystemExit('run.sh: --from must be a multiple of $dt')
print(n)") || exit 2
t_end=$(python3 -c "print(repr(($from_steps + $steps) * $dt))")
case_file="$out/case.toml"
make_case "$source_case" "$case_file" "$t_end" 0.0
start=""
if [ "$from_steps" -gt 0 ]; then
  start="$base/from_$from"
  if [ ! -f "$start/checkpoint_latest.h5" ]; then
    t_from=$(python3 -c "print(repr($from_steps * $dt))")
    make_case "$shipped" "$base/case_from.toml" "$t_from" "$t_from"
    echo "== computing the start at t = $t_from s once ($from_steps steps from rest) into $start"
    "$tumble" run "$base/case_from.toml" -o "$start" --overwrite -q > "$base/from_$from.log" 2>&1
  fi
fi

# Faces of the finest level, from the mesh report of `tumble check` (its last "level" line).
faces=$("$tumble" check "$case_file" | sed -n 's/^ *level [0-9]*: [0-9]* elements.*, \([0-9]*\) faces.*/\1/p' | tail -1)
[ -n "$faces" ] || { echo "run.sh: no face count in the check report" >&2; exit 1; }

results="$out/results.md"
{
  echo "# ten Cate E4, 80 x 80 x 128, $steps fluid steps of $dt s from t = $from s${variant:+ ($(basename "$variant"))}"
  echo
  echo "Machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo); $(date -u +%Y-%m-%dT%H:%MZ); commit $(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo
} > "$results"

for t in $threads; do
  wait_for_quiet
  # STREAM copy with the same thread count, just before the run.
  copy=$(OMP_NUM_THREADS=$t "$stream" --benchmark_filter="BM_StreamCopy/threads:$t/" \
           --benchmark_format=json 2>/dev/null |
         python3 -c 'import json,sys; print("%.2f" % json.load(sys.stdin)["benchmarks"][0]["GB/s"])')
  run="$out/t$t"
  echo "== $t thread(s): STREAM copy $copy GB/s; running $steps steps from t = $from s (load $(cut -d' ' -f1 /proc/loadavg))"
  restart=()
  if [ -n "$start" ]; then
    rm -rf "$run"
    cp -a "$start" "$run"  # the window continues a copy of the start, which stays as it is
    restart=(--restart "$run/checkpoint_latest.h5")
  else
    restart=(--overwrite)
  fi
  /usr/bin/time -f "%M" -o "$out/t$t.rss" \
    "$tumble" run "$case_file" -o "$run" "${restart[@]}" --threads "$t" -q > "$out/t$t.log" 2>&1
  python3 - "$run/summary.txt" "$out/t$t.rss" "$t" "$copy" "$steps" "$faces" >> "$results" <<'PY'
import re, sys
summary, rss_file, threads, copy, steps, faces = sys.argv[1:7]
faces = int(faces)
text = open(summary).read()
per_step = float(re.search(r"([0-9.]+) s per step", text).group(1))
elements = int(re.search(r"(\d+) elements on the finest", text).group(1))
phases = dict((m.group(1).strip(), float(m.group(2)))
              for m in re.finditer(r"^(\w[\w :,]*?)\s+([0-9.]+)\s+[0-9.]+%$", text, re.M))
rss = int(open(rss_file).read().split()[-1]) * 1024
# Unknowns of the finest level: 3 velocity components per face, one pressure per element.
unknowns = 3 * faces + elements
step_phases = [k for k in phases if k not in ("setup", "rows", "frames", "checkpoint", "other")]
step_total = sum(phases[k] for k in step_phases)
print(f"## {threads} thread(s)\n")
print(f"- STREAM copy: {copy} GB/s ({threads} thread(s), measured just before the run)")
print(f"- {per_step:.3f} s per fluid step over {steps} steps; set-up {phases.get('setup', 0):.1f} s")
counts = re.search(r"per step ([^;]*iterations)", text)
if counts:
    print(f"- per step {counts.group(1)}")
print(f"- peak resident memory {rss / 2**30:.2f} GiB = {rss / unknowns:.0f} bytes per unknown "
      f"({unknowns:,} unknowns: 3 x {faces:,} faces + {elements:,} elements)\n")
print("| phase of the step | seconds per step | share |")
print("|---|---|---|")
for k in step_phases:
    print(f"| {k} | {phases[k] / int(steps):.3f} | {100 * phases[k] / step_total:.1f} % |")
print()
PY
  tail -n 20 "$results"
done
echo "results: $results"
