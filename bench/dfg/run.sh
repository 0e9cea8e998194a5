#!/usr/bin/env bash
# DFG 3D-1Z benchmark (issue 4; docs/validation.md "DFG 3D-1Z", docs/performance.md): time to
# the steady state per mesh level with BUILD_DIR/bench/dfg_steady (bench/dfg/dfg_steady.cpp),
# one level per process, each after waiting for a quiet machine, then one markdown table.
#
#   bash bench/dfg/run.sh BUILD_DIR [options]
#     --levels "1 2 3"   refinement levels of the 560-element coarse mesh (default "1 2 3":
#                        4,480 / 35,840 / 286,720 elements; Galerkin is unstable on level 0)
#     --threads "1"      OMP_NUM_THREADS values, each level run once per value (default 1)
#     --scheme S         fs | be | cn (default fs, the fractional-step theta scheme)
#     --dt DT            macro time step (default 0.25)
#     --stab S           none | sd | upwind (default none: Galerkin, the series of
#                        docs/validation.md)
#     --tol T            steady when the relative velocity change per step < T (default 1e-5)
#     --nl-tol T         nonlinear (defect correction) rel_tol per sub-step (default 1e-2; the
#                        steady state does not depend on it)
#     --max-load L       wait until the 1-minute load average is below L before each run
#                        (default 1.2; 0 = do not wait)
#     --wait-minutes M   give up waiting after M minutes and run anyway (default 60)
#
# Results: BUILD_DIR/bench/dfg/L<level>-t<threads>.txt (the driver's log), .rss (its peak
# resident memory, /usr/bin/time) and results.md (with the memory per unknown).
set -euo pipefail

build_dir=$(cd "${1:?usage: run.sh BUILD_DIR [options]}" && pwd)
shift
levels="1 2 3"
threads="1"
scheme=fs
dt=0.25
stab=none
tol=1e-5
nl_tol=1e-2
max_load=1.2
wait_minutes=60
while [ $# -gt 0 ]; do
  case "$1" in
    --levels) levels=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --scheme) scheme=$2; shift 2 ;;
    --dt) dt=$2; shift 2 ;;
    --nl-tol) nl_tol=$2; shift 2 ;;
    --stab) stab=$2; shift 2 ;;
    --tol) tol=$2; shift 2 ;;
    --max-load) max_load=$2; shift 2 ;;
    --wait-minutes) wait_minutes=$2; shift 2 ;;
    *) echo "run.sh: unknown option $1" >&2; exit 1 ;;
  esac
done
exe="$build_dir/bench/dfg_steady"
if [ ! -x "$exe" ]; then
  echo "run.sh: $exe not built (cmake --build BUILD_DIR --target dfg_steady)" >&2
  exit 1
fi
out="$build_dir/bench/dfg"
mkdir -p "$out"

. "$(dirname "$0")/../wait_quiet.sh"

for t in $threads; do
  for l in $levels; do
    wait_for_quiet
    load=$(cut -d' ' -f1-3 /proc/loadavg)
    echo "### dfg_steady level $l, $t thread(s) (load $load)"
    log="$out/L$l-t$t.txt"
    # A run that does not reach the tolerance exits 1; its RESULT line is still tabulated.
    OMP_NUM_THREADS=$t /usr/bin/time -f "%M" -o "$out/L$l-t$t.rss" "$exe" --level "$l" \
      --scheme "$scheme" --dt "$dt" --stab "$stab" --tol "$tol" --nl-tol "$nl_tol" --every 10 \
      2>&1 | tee "$log" || true
    echo "$load" > "$out/L$l-t$t.load"
  done
done

python3 - "$out" "$levels" "$threads" > "$out/results.md" <<'PYEOF'
import os, sys
out, levels, threads = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
ref = {"cD": 6.18533, "cL": 0.009401, "dp": 0.171007}

def result(path):
    if not os.path.exists(path):
        return None
    for line in open(path):
        if line.startswith("RESULT "):
            return dict(kv.split("=", 1) for kv in line.split()[1:])
    return None

def rel(r, k):
    return "%+.2f %%" % (100.0 * (float(r[k]) - ref[k]) / ref[k])

def memory(r, path):
    """Peak resident memory per unknown (3 velocity components per face, one pressure per
    element): the figure issue 20 asks the benchmarks to report."""
    if not os.path.exists(path):
        return "?"
    words = open(path).read().split()
    if not words or not words[-1].isdigit():
        return "?"
    unknowns = 3 * int(r["faces"]) + int(r["elements"])
    return "%.0f" % (int(words[-1]) * 1024 / unknowns)

print("| level | elements | faces | threads | load | steps | converged | set-up s | "
      "steady s | s/step | c_D (vs 6.18533) | c_L (vs 0.009401) | dp (vs 0.171007) | "
      "c_D surface | peak memory B per unknown |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for t in threads:
    for l in levels:
        r = result(os.path.join(out, "L%s-t%s.txt" % (l, t)))
        lp = os.path.join(out, "L%s-t%s.load" % (l, t))
        load = open(lp).read().split()[0] if os.path.exists(lp) else "?"
        if r is None:
            print("| %s | - | - | %s | %s | no result | | | | | | | | | |" % (l, t, load))
            continue
        steps = int(r["steps"])
        print("| %s | %s | %s | %s | %s | %d | %s | %s | %s | %.3g | %s (%s) | %s (%s) | %s (%s) "
              "| %s | %s |" % (l, r["elements"], r["faces"], t, load, steps,
                               "yes" if r["converged"] == "1" else "no", r["setup_s"],
                               r["steady_s"], float(r["steady_s"]) / max(steps, 1), r["cD"],
                               rel(r, "cD"), r["cL"], rel(r, "cL"), r["dp"], rel(r, "dp"),
                               r["cD_surf"],
                               memory(r, os.path.join(out, "L%s-t%s.rss" % (l, t)))))
PYEOF
echo "results: $out/results.md"
cat "$out/results.md"
