#!/usr/bin/env bash
# Drag of a sphere held fixed in a uniform stream (bench/sphere_drag/README.md): parameter
# sweeps of BUILD_DIR/bench/sphere_drag_study (bench/sphere_drag/sphere_drag_study.cpp), one
# run per process, each after waiting for a quiet machine (bench/wait_quiet.sh), then one
# markdown table of C_D (AP1, AP2) against Schiller-Naumann and Clift-Grace-Weber.
#
#   bash bench/sphere_drag/run.sh BUILD_DIR [--sweeps "NAME ..."] [--threads T]
#                                 [--max-load L] [--wait-minutes M] [--table-only]
#   sweeps (default: all, in this order):
#     test         the set-up of tests/regression/sphere_stream_drag_test.cpp (Re 20, d/h 8,
#                  box 6 x 4 x 4 d, moving side walls, shift h/4) and its Re 10 / 40 variants
#     resolution   d/h = 6, 8, 12, 16 in the test's box (shift h/4)
#     position     d/h = 8, sphere centre shifted by 0, h/4, h/2 along every axis
#     confinement  d/h = 8, side W = 3, 4, 6, 8 d with moving walls, W = 4, 6, 8 d with
#                  do-nothing sides (the two bracket the unbounded drag)
#     length       d/h = 8, W = 4: upstream 2 / 4 d, downstream 4 / 8 d
#     stabilisation  the test's set-up with streamline diffusion (delta* 0.1) and Galerkin
#     outside     d/h = 8, 12, 16 without the (P28) faces (--outside free: the faces of boundary
#                 elements outside the sphere are left free), against the resolution sweep
#     interpolate  the outside faces by the line interpolation (--outside interpolate,
#                 [coupling] outside_rule = "line_interpolation"), at the regression test's
#                 tolerances (nonlinear 1e-2, steady 1e-4): the test's set-up, shifts 0 and
#                 h/2, do-nothing sides at W = 6 and 8 d, d/h 12
# The runs are deterministic: a case already run (a log in the output folder whose first line
# is "case: <the same options>") is copied, not repeated. --table-only: tabulate the existing
# logs of the sweeps, run nothing. Each run uses OMP_NUM_THREADS=T (default 2).
# Logs: BUILD_DIR/bench/sphere_drag/<sweep>-<n>.txt; table: BUILD_DIR/bench/sphere_drag/results.md
set -euo pipefail

build_dir=$(cd "${1:?usage: run.sh BUILD_DIR [options]}" && pwd)
shift
sweeps="test resolution position confinement length stabilisation outside interpolate"
threads=2
max_load=1.2
wait_minutes=30
table_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --sweeps) sweeps=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --max-load) max_load=$2; shift 2 ;;
    --wait-minutes) wait_minutes=$2; shift 2 ;;
    --table-only) table_only=1; shift ;;
    *) echo "run.sh: unknown option $1" >&2; exit 1 ;;
  esac
done
exe="$build_dir/bench/sphere_drag_study"
if [ ! -x "$exe" ]; then
  echo "run.sh: $exe not built (cmake --build BUILD_DIR --target sphere_drag_study)" >&2
  exit 1
fi
out="$build_dir/bench/sphere_drag"
mkdir -p "$out"
. "$(dirname "$0")/../wait_quiet.sh"

# The test's set-up; every sweep changes some of these.
base="--re 20 --dh 8 --width 4 --up 2 --down 4 --sides wall --shift 0.25"

cases_of() {
  case "$1" in
    test) echo "$base|$base --re 10|$base --re 40" ;;
    resolution) echo "$base --dh 6|$base|$base --dh 12|$base --dh 16" ;;
    position) echo "$base --shift 0|$base|$base --shift 0.5" ;;
    confinement)
      echo "$base --width 3|$base|$base --width 6|$base --width 8|$base --sides open|$base \
--sides open --width 6|$base --sides open --width 8" ;;
    length) echo "$base|$base --up 4|$base --down 8|$base --up 4 --down 8" ;;
    stabilisation) echo "$base|$base --stab sd --delta 0.1|$base --stab none" ;;
    outside)
      echo "$base --outside free|$base --dh 12 --outside free|$base --dh 16 --outside free" ;;
    interpolate)
      local li="--outside interpolate --nl-tol 1e-2 --tol 1e-4"
      echo "$base $li|$base --shift 0 $li|$base --shift 0.5 $li|$base --sides open --width 6 \
$li|$base --sides open --width 8 $li|$base --dh 12 $li" ;;
    *) echo "run.sh: unknown sweep $1" >&2; exit 1 ;;
  esac
}

for sweep in $sweeps; do
  [ "$table_only" = 1 ] && break
  IFS='|' read -r -a cases <<< "$(cases_of "$sweep")"
  n=0
  for c in "${cases[@]}"; do
    n=$((n + 1))
    log="$out/$sweep-$n.txt"
    prev=$(grep -lxF "case: $c" "$out"/*.txt 2>/dev/null | xargs -r grep -l '^RESULT ' |
           head -n 1 || true)
    if [ -n "$prev" ]; then
      [ "$prev" -ef "$log" ] || cp "$prev" "$log"
      echo "### $sweep $n: $c (done: ${prev##*/})"
      continue
    fi
    wait_for_quiet
    echo "### $sweep $n: $c (load $(cut -d' ' -f1 /proc/loadavg))"
    echo "case: $c" > "$log"
    # A run that does not reach the steady state exits 1; its RESULT line is still tabulated.
    # shellcheck disable=SC2086
    OMP_NUM_THREADS=$threads "$exe" $c --max-steps 400 --every 20 2>&1 | tee -a "$log" || true
    echo "load_after=$(cut -d' ' -f1 /proc/loadavg)" >> "$log"
  done
done

python3 - "$out" "$sweeps" > "$out/results.md" <<'PYEOF'
import glob, os, re, sys
out, sweeps = sys.argv[1], sys.argv[2].split()

def result(path):
    for line in open(path):
        if line.startswith("RESULT "):
            return dict(kv.split("=", 1) for kv in line.split()[1:])
    return None

def dev(x, ref):
    return "%+.1f %%" % (100.0 * (x / ref - 1.0))

# Logs written before AP1 had the momentum-flux term (commit e1c0df4) carry it as cd_ap1_flux
# (the same formula, computed by the study): that is the AP1 of the table.
print("| sweep | Re | d/h | box up+down x W x W (d) | sides | shift (h) | stab | outside | "
      "steps | C_D AP1 | C_D AP2 | reaction | AP1 vs SN / CGW | AP2 vs SN / CGW | r_eq / R | "
      "wall s |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for sweep in sweeps:
    logs = sorted(glob.glob(os.path.join(out, sweep + "-*.txt")),
                  key=lambda p: int(re.search(r"-(\d+)\.txt$", p).group(1)))
    for p in logs:
        r = result(p)
        if r is None:
            print("| %s | (no result: %s) |" % (sweep, os.path.basename(p)))
            continue
        a1 = float(r.get("cd_ap1_flux", r["cd_ap1"]))
        a2, sn, cgw = (float(r[k]) for k in ("cd_ap2", "cd_sn", "cd_cgw"))
        box = "%s+%s x %s x %s" % (r["up"], r["down"], r["width"], r["width"])
        react = "%.4f" % float(r["cd_reaction"]) if "cd_reaction" in r else "-"
        steps = r["steps"] + ("" if r["steady"] == "1" else " (not steady)")
        print("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %.4f | %.4f | %s | %s / %s | "
              "%s / %s | %s | %s |"
              % (sweep, r["re"], r["dh"], box, r["sides"], r["shift"], r["stab"],
                 r.get("outside", "blend"), steps, a1, a2, react, dev(a1, sn), dev(a1, cgw),
                 dev(a2, sn), dev(a2, cgw), r["req_r"], r["wall_s"]))
PYEOF
echo "results: $out/results.md"
cat "$out/results.md"
