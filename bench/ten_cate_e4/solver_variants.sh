#!/usr/bin/env bash
# Solver variants of the shipped ten Cate E4 case (cases/ten_cate_e4/case.toml): the same
# window of plateau steps with other momentum / pressure solver tables, one run.sh --case run
# each, then one table of seconds per step, the momentum and pressure shares, the iteration
# counts and the sphere's velocity at the window's end (how much a variant moves the result).
# The figures of docs/performance.md, "Solver settings of the shipped case".
#
#   bash bench/ten_cate_e4/solver_variants.sh BUILD_DIR [--from T] [--steps N] [--threads T]
#     --from T      window start (default 0.5: the settling plateau; the start checkpoint is
#                   run.sh's, computed once)
#     --steps N     steps per window (default 5)
#     --threads T   one thread count (default 2)
#     --max-load L  wait until the 1-minute load average is below L before the first variant
#                   (default 1.2; 0 = do not wait); the variants then run back to back (each
#                   would otherwise wait for the load of the one before to decay)
#
# Each variant replaces the solver tables of the shipped case (from [fluid.momentum.solver] up
# to [coupling]) by its own; "defaults" has none (fluid::default_momentum_solver() and
# default_pressure_solver()). Variant cases and results: BUILD_DIR/bench/ten_cate_e4/variants/.
set -euo pipefail

build_dir=$(cd "${1:?usage: solver_variants.sh BUILD_DIR [options]}" && pwd)
shift
from=0.5
steps=5
threads=2
max_load=1.2
wait_minutes=60
while [ $# -gt 0 ]; do
  case "$1" in
    --from) from=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --max-load) max_load=$2; shift 2 ;;
    *) echo "solver_variants.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
dir="$build_dir/bench/ten_cate_e4/variants"
mkdir -p "$dir"

# The variant case files.
python3 - "$repo/cases/ten_cate_e4/case.toml" "$dir" <<'PY'
import sys
shipped, out = sys.argv[1:3]
text = open(shipped).read()
head, rest = text.split("[fluid.momentum.solver]", 1)
head = head[:head.rfind("\n# The solvers of")] + "\n" if "\n# The solvers of" in head else head
tail = "[coupling]" + rest.split("[coupling]", 1)[1]
mom = lambda pre, post: (
    f'[fluid.momentum.solver]\ntype = "multigrid"\nrel_tol = 1e-3\nmax_iter = 25\n'
    f'pre_steps = {pre}\npost_steps = {post}\n\n[fluid.momentum.solver.smoother]\ntype = "ilu0"\n\n')
pres = lambda tol, pre, post: (
    f'[fluid.pressure.solver]\ntype = "cg"\nrel_tol = {tol}\nmax_iter = 100\n\n'
    f'[fluid.pressure.solver.preconditioner]\ntype = "multigrid"\npre_steps = {pre}\n'
    f'post_steps = {post}\n\n[fluid.pressure.solver.preconditioner.coarse]\npin_mean = true\n\n')
variants = {
    "defaults": "",
    "mom_v21": mom(2, 1),
    "mom_v12": mom(1, 2),
    "mom_v11": mom(1, 1),
    "p_tol1e-8": pres("1e-8", 2, 2),
    "p_v11": pres("1e-10", 1, 1),
    "mom_v21_p_tol1e-8": mom(2, 1) + pres("1e-8", 2, 2),
    "mom_v21_p_tol1e-8_v11": mom(2, 1) + pres("1e-8", 1, 1),
}
for name, tables in variants.items():
    open(f"{out}/{name}.toml", "w").write(head + tables + tail)
print(" ".join(variants))
PY

names=$(ls "$dir"/*.toml | xargs -n1 basename | sed 's/\.toml$//' | sort)
source "$here/../wait_quiet.sh"
wait_for_quiet
for name in $names; do
  bash "$here/run.sh" "$build_dir" --case "$dir/$name.toml" --from "$from" --steps "$steps" \
    --threads "$threads" --max-load 0 > "$dir/$name.log" 2>&1
done

# One table from the runs' summaries and coupling series.
python3 - "$build_dir/bench/ten_cate_e4" "$threads" $names <<'PY'
import csv, re, sys
base, threads, names = sys.argv[1], sys.argv[2], sys.argv[3:]
print("| variant | s per step | momentum s | pressure s | MG cycles | pressure its | v_z at the end [m/s] |")
print("|---|---|---|---|---|---|---|")
for name in names:
    run = f"{base}/{name}/t{threads}"
    text = open(f"{run}/summary.txt").read()
    steps = int(re.search(r"(\d+) steps \(from step", text).group(1))
    per_step = float(re.search(r"([0-9.]+) s per step", text).group(1))
    phase = lambda k: float(re.search(rf"^fluid: {k}\s+([0-9.]+)", text, re.M).group(1)) / steps
    cycles = re.search(r"([0-9.]+) multigrid cycles", text).group(1)
    pits = re.search(r"([0-9.]+) pressure iterations", text).group(1)
    vz = list(csv.DictReader(open(f"{run}/coupling.csv")))[-1]["vz"]
    print(f"| {name} | {per_step:.3f} | {phase('momentum solves'):.2f} | "
          f"{phase('pressure solves'):.2f} | {cycles} | {pits} | {float(vz):.10f} |")
PY
