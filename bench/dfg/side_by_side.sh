#!/usr/bin/env bash
# DFG 3D-1Z side by side with OpenFOAM (issue 20): the peer case ../shared/peers/openfoam-dfg3d1z
# (simpleFoam, SIMPLEC, R = 2: 462,080 cells) and tumble's steady solve of the same flow
# (BUILD_DIR/bench/dfg_steady --scheme steady), one after the other on this machine, each after
# waiting for a quiet machine. Prints both rows (c_D, c_L, dp and their errors against
# Braack & Richter 2006, wall time) and the time ratio, and writes them to
# BUILD_DIR/bench/dfg/side_by_side.md.
#
#   bash bench/dfg/side_by_side.sh BUILD_DIR [options]
#     --R R              OpenFOAM mesh factor (default 2; 1: 57,760 cells, 3: 1,559,520)
#     --np N             OpenFOAM MPI ranks and tumble threads (default 2)
#     --levels "2 3"     tumble refinement levels (default "3": 286,720 elements)
#     --stab S           tumble's stabilisation: none | sd | upwind (default none: Galerkin)
#     --skip-peer        only tumble (reuses the last peer summary)
#     -- ARGS            further arguments for dfg_steady (e.g. --lin-tol 0.05 --restart 30)
#
# The peer needs Debian's openfoam package (apt-get install -y openfoam, about 70 MB); the
# script installs it when simpleFoam is missing. tumble's time is the driver's set-up plus the
# steady solve (from the mesh generator on), OpenFOAM's is the wall time of simpleFoam alone
# (blockMesh and decomposePar excluded), so the comparison is if anything in OpenFOAM's favour.
set -euo pipefail

build_dir=$(cd "${1:?usage: side_by_side.sh BUILD_DIR [options]}" && pwd)
shift
R=2
np=2
levels="3"
stab=none
skip_peer=0
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --R) R=$2; shift 2 ;;
    --np) np=$2; shift 2 ;;
    --levels) levels=$2; shift 2 ;;
    --stab) stab=$2; shift 2 ;;
    --skip-peer) skip_peer=1; shift ;;
    --) shift; extra=("$@"); break ;;
    *) echo "side_by_side.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
peer=$(cd "$repo/../shared/peers/openfoam-dfg3d1z" 2>/dev/null && pwd) ||
  { echo "side_by_side.sh: ../shared/peers/openfoam-dfg3d1z not found" >&2; exit 1; }
driver="$build_dir/bench/dfg_steady"
[ -x "$driver" ] || { echo "side_by_side.sh: $driver not built" >&2; exit 1; }
source "$here/../wait_quiet.sh"
out="$build_dir/bench/dfg"
mkdir -p "$out"
max_load=1.2
wait_minutes=60

if [ "$skip_peer" = 0 ]; then
  if ! command -v simpleFoam > /dev/null; then
    echo "== installing Debian's openfoam (the peer)"
    apt-get install -y openfoam > "$out/apt-openfoam.log" 2>&1 ||
      { echo "side_by_side.sh: apt-get install openfoam failed (see $out/apt-openfoam.log)" >&2; exit 1; }
  fi
  wait_for_quiet
  echo "== OpenFOAM simpleFoam, R = $R, $np ranks (load $(cut -d' ' -f1 /proc/loadavg))"
  "$peer/Allrun" "$R" "$np" "$out/openfoam" > "$out/openfoam_r${R}_np${np}.log" 2>&1
  cp "$out/openfoam/r${R}_np${np}/summary.json" "$out/openfoam_r${R}_np${np}.json"
fi
peer_json="$out/openfoam_r${R}_np${np}.json"
[ -f "$peer_json" ] || { echo "side_by_side.sh: no peer result $peer_json" >&2; exit 1; }

for level in $levels; do
  wait_for_quiet
  echo "== tumble steady solve, level $level, $np threads (load $(cut -d' ' -f1 /proc/loadavg))"
  /usr/bin/time -f "%e %M" -o "$out/steady_L$level.time" \
    env OMP_NUM_THREADS="$np" "$driver" --level "$level" --scheme steady --stab "$stab" \
    --tol 1e-6 "${extra[@]}" > "$out/steady_L$level.txt" 2>&1
done

python3 - "$peer_json" "$out" "$np" "$R" $levels <<'PY' | tee "$out/side_by_side.md"
import json, re, sys
peer_json, out, np_, R = sys.argv[1:5]
levels = sys.argv[5:]
REF = {"cD": 6.18533, "cL": 0.009401, "dp": 0.171007}  # Braack & Richter (2006)
peer = json.load(open(peer_json))

def err(v, key):
    return 100.0 * (v - REF[key]) / REF[key]

# The keys of the peer's extract.py.
p_cd, p_cl, p_dp = peer["cD"], peer["cL"], peer["dp_probe"]
p_t, p_cells = peer["wall_s"], peer["cells"]
print(f"# DFG 3D-1Z side by side: OpenFOAM simpleFoam (R = {R}, {np_} ranks) and tumble "
      f"(steady solve, {np_} threads)\n")
print("| code | mesh | c_D (error) | c_L (error) | dp (error) | wall time | time / OpenFOAM's |")
print("|---|---|---|---|---|---|---|")
print(f"| OpenFOAM v1912 simpleFoam | {p_cells} cells | {p_cd:.5f} ({err(p_cd, 'cD'):+.2f} %) | "
      f"{p_cl:.6f} ({err(p_cl, 'cL'):+.2f} %) | {p_dp:.5f} ({err(p_dp, 'dp'):+.2f} %) | "
      f"{p_t:.1f} s | 1 |")
for level in levels:
    text = open(f"{out}/steady_L{level}.txt").read()
    m = re.search(r"^RESULT (.*)$", text, re.M)
    if not m:
        print(f"| tumble level {level} | (no RESULT line: see {out}/steady_L{level}.txt) |")
        continue
    r = dict(kv.split("=", 1) for kv in m.group(1).split())
    wall = float(open(f"{out}/steady_L{level}.time").read().split()[0])
    cd, cl, dp = float(r["cD"]), float(r["cL"]), float(r["dp"])
    print(f"| tumble level {level} | {r['elements']} elements | {cd:.5f} ({err(cd, 'cD'):+.2f} %) | "
          f"{cl:.6f} ({err(cl, 'cL'):+.2f} %) | {dp:.5f} ({err(dp, 'dp'):+.2f} %) | "
          f"{wall:.1f} s (set-up {float(r['setup_s']):.1f} s, solve {float(r['steady_s']):.1f} s) | "
          f"{wall / p_t:.2f} |")
PY
