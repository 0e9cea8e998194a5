#!/usr/bin/env python3
"""ten Cate et al. (2002) single settling sphere: plot and tabulate coupled tumble runs.

Reads OUTDIR/coupling.csv (`time,id,radius,x,y,z,vx,vy,vz,...`, SI) and case.effective.toml of
each run; one PNG, two panels against t: settling velocity u = -vz [m/s] and gap/d =
(z - R - z_floor)/(2R), z_floor = [mesh] lower z. Runs are lines labelled "AP1 80x80x128" (AP1/AP2
= [coupling] loads lebedev/staircase; cells times 2^refinements), the digitised experimental
curves markers, the Table II peak velocity a dashed line.

Reference data: shared/reference/ten_cate.md (Table II u_max = 0.0360 m/s for E1, mu = 0.373
Pa s; 0.1222 m/s for E4, mu = 0.058 Pa s; impact at about 4.1 s / 1.2 s), digitisations
shared/reference/ten_cate/{E1,E4}_{vz,hd}_*.csv (t_s, vz_m_per_s | gap_over_d; --reference-dir).

Per run it prints u_max (largest sample refined by the vertex of the parabola through it and
its neighbours: moves it by at most a quarter of the sample-to-sample jitter), its time, the
deviation from Table II in %, the same for the largest mean of two consecutive samples (the
staggered coupling can alternate from one fluid step to the next by about 1 % at density ratio
1.15; the plain u_max follows the upper envelope of that numerical mode, the two-step mean
removes a period-2 mode exactly), and the impact time: the first time gap/d < 0.1 (--impact-gap),
interpolated linearly. Why 0.1: at the seed resolution h = d/12 = 0.083 d a thinner film is
about one element or less, so the rest of the approach is set by the DEM contact, not resolved
flow; and lubrication slows the experimental spheres so much that the digitisations end at
gap/d = 0.03-0.12 near the quoted impact times, so a smaller threshold would leave them without
an impact time (theirs are printed too).

Mesh series: runs of one case and one load method with >= 3 mesh sizes h (h = cube root of the
element volume) whose ratio r = h_1/h_2 = h_2/h_3 is constant (within 2 %) give, for the three
finest, the observed order and the Richardson estimate of u_max for u_h = u* + C h^p:
    p  = ln((u_1 - u_2) / (u_2 - u_3)) / ln r,      u* = u_3 + (u_3 - u_2) / (r^p - 1),
with u_1 the coarsest. A non-monotone triple ((u_1 - u_2)/(u_2 - u_3) <= 0) has no order.

Usage:
    python3 tools/plot_ten_cate.py RUN_DIR [RUN_DIR ...] [--case E1|E4|auto] [-o PNG] [--table]
        [--impact-gap 0.1] [--reference-dir DIR]
--case auto (default) picks E1/E4 from [fluid] viscosity and says so; --table prints Markdown
tables. A missing file or column: exit status 2. Without numpy/matplotlib (a pyenv python3 first
on PATH) the script re-runs itself with /usr/bin/python3.
"""

import argparse
import csv
import glob
import math
import os
import sys

SYSTEM_PYTHON = "/usr/bin/python3"

try:
    import tomllib  # Python >= 3.11

    import matplotlib
    import numpy as np
except ImportError:  # e.g. a pyenv python3 first on PATH: re-run with the system interpreter
    if os.path.realpath(sys.executable) != os.path.realpath(SYSTEM_PYTHON) and os.access(
            SYSTEM_PYTHON, os.X_OK):
        os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON] + sys.argv)
    sys.exit(f"{os.path.basename(sys.argv[0])}: needs Python >= 3.11 with numpy and matplotlib "
             "(Debian python3-numpy, python3-matplotlib)")

PROG = "plot_ten_cate.py"  # message prefix; plot_dkt.py sets its own name
DEFAULT_REFERENCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference", "ten_cate")
REQUIRED = ("time", "id", "radius", "x", "y", "z", "vx", "vy", "vz")
LOADS = {"lebedev": "AP1", "staircase": "AP2"}
# ten Cate et al. Tables I-II (shared/reference/ten_cate.md).
CASES = {"E1": {"mu": 0.373, "rho_f": 970.0, "u_max": 0.0360, "t_impact": 4.1},
         "E4": {"mu": 0.058, "rho_f": 960.0, "u_max": 0.1222, "t_impact": 1.2}}


class ToolError(Exception):
    """A missing or unusable input: the message is printed and the exit status is 2."""


def warn(message, _seen=set()):
    if message not in _seen:  # each warning once
        _seen.add(message)
        print(f"{PROG}: warning: {message}", file=sys.stderr)


def info(message):  # to stderr: stdout holds only the results
    print(f"{PROG}: {message}", file=sys.stderr)


def import_pyplot():
    matplotlib.use("Agg")  # no display needed
    import matplotlib.pyplot as plt
    return plt


def read_coupling(run_dir, required=REQUIRED):
    """{id: {column: numpy array sorted by time}} of RUN_DIR/coupling.csv. Rows that do not
    parse (a torn last line of a killed run) are skipped with a warning."""
    path = os.path.join(run_dir, "coupling.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f.read().splitlines()))
    except OSError as e:
        raise ToolError(f"cannot read {path}: {e.strerror}")
    if not rows:
        raise ToolError(f"{path} is empty")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in required if c not in header]
    if missing:
        raise ToolError(f"{path} has no column(s) {', '.join(missing)} "
                        f"(header: {','.join(header)})")
    values = []
    last = max((i for i, r in enumerate(rows) if r), default=0)
    for i, row in enumerate(rows[1:], start=1):
        if not row:
            continue
        try:
            if len(row) != len(header):
                raise ValueError(f"{len(row)} fields, expected {len(header)}")
            values.append([float(v) for v in row])
        except ValueError as e:
            what = "torn last line" if i == last else "unreadable line"
            warn(f"{path}:{i + 1}: {what} ({e}); skipped")
    if not values:
        raise ToolError(f"{path} has no data rows")
    table = np.array(values)
    col = {name: k for k, name in enumerate(header)}
    out = {}
    for pid in np.unique(table[:, col["id"]]):
        sel = table[table[:, col["id"]] == pid]
        sel = sel[np.argsort(sel[:, col["time"]], kind="stable")]
        out[int(pid)] = {name: sel[:, k] for name, k in col.items()}
    return out


def read_case(run_dir):
    """The parsed RUN_DIR/case.effective.toml."""
    path = os.path.join(run_dir, "case.effective.toml")
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except OSError as e:
        raise ToolError(f"cannot read {path}: {e.strerror}")
    except tomllib.TOMLDecodeError as e:
        raise ToolError(f"{path}: not valid TOML: {e}")


def get(case, dotted, run_dir, why, required=True):
    """case['a']['b'] for dotted = 'a.b'. A missing key raises ToolError (required) or warns and
    returns None; `why` says what the key is needed for."""
    node = case
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            message = f"{run_dir}/case.effective.toml: no key {dotted} (needed for {why})"
            if required:
                raise ToolError(message)
            warn(message)
            return None
        node = node[part]
    return node


def mesh_spacing(case, run_dir):
    """(hx, hy, hz) of the finest level of a [mesh] kind = "box"; None (warns) otherwise."""
    kind = get(case, "mesh.kind", run_dir, "the mesh size", required=False)
    if kind is not None and kind != "box":
        warn(f"{run_dir}: mesh kind '{kind}' is not a box: no mesh size")
    parts = [get(case, f"mesh.{k}", run_dir, "the mesh size", required=False)
             for k in ("cells", "lower", "upper", "refinements")]
    if kind != "box" or any(p is None for p in parts):
        return None
    cells, lower, upper, ref = parts
    return tuple((upper[k] - lower[k]) / (cells[k] * 2 ** ref) for k in range(3))


def run_label(case, run_dir):
    """'AP1 80x80x128' from [coupling] loads and [mesh]; the folder name if a key is missing."""
    name = os.path.basename(os.path.normpath(run_dir))
    loads = get(case, "coupling.loads", run_dir, "the plot label", required=False)
    cells = get(case, "mesh.cells", run_dir, "the plot label", required=False)
    ref = get(case, "mesh.refinements", run_dir, "the plot label", required=False)
    if loads is None or cells is None or ref is None:
        return name
    n = "x".join(str(c * 2 ** ref) for c in cells)
    return f"{LOADS.get(loads, loads)} {n}"


def unique_labels(labels, dts, names):
    """Adds dt where runs differ in it, then the folder name where labels still collide."""
    if len(set(labels)) < len(labels) and None not in dts and len(set(dts)) > 1:
        labels = [f"{lab} dt={dt * 1e3:g} ms" for lab, dt in zip(labels, dts)]
    return [f"{lab} ({n})" if labels.count(lab) > 1 else lab for lab, n in zip(labels, names)]


def peak(t, u):
    """(u_max, t_max): the largest sample refined by the vertex of the parabola through it and
    its neighbours (kept only when the vertex lies between them)."""
    i = int(np.argmax(u))
    if 0 < i < len(u) - 1:
        tt, uu = t[i - 1:i + 2] - t[i], u[i - 1:i + 2]
        a, b, c = np.polyfit(tt, uu, 2)
        if a < 0:
            tv = -b / (2 * a)
            if tt[0] <= tv <= tt[2]:
                return max(float(c - b * b / (4 * a)), float(u[i])), float(t[i] + tv)
    return float(u[i]), float(t[i])


def two_step_mean_peak(u):
    """Largest mean of two consecutive samples: u_max without the staggered coupling's
    alternation from one fluid step to the next (a mode of period 2 dt, not part of the
    settling curve; the plain u_max picks its upper envelope)."""
    u = np.asarray(u, float)
    return float(np.max(0.5 * (u[1:] + u[:-1]))) if len(u) > 1 else float(u[0])


def first_crossing(t, y, level):
    """First time y < level, linearly interpolated between samples; None if never."""
    below = np.nonzero(np.asarray(y) < level)[0]
    if len(below) == 0:
        return None
    if below[0] == 0:
        return float(t[0])
    k = int(below[0])
    y0, y1 = y[k - 1], y[k]
    return float(t[k - 1] + (level - y0) / (y1 - y0) * (t[k] - t[k - 1]))


def richardson(h, u):
    """(p, u*, r) of three values u at mesh sizes h (coarse to fine, constant ratio r) for
    u_h = u* + C h^p; p and u* are None for a non-monotone triple."""
    r = h[0] / h[1]
    q = (u[0] - u[1]) / (u[1] - u[2]) if u[1] != u[2] else float("nan")
    if not q > 0:
        return None, None, r
    p = math.log(q) / math.log(r)  # u* = u_3 + (u_3 - u_2) / (r^p - 1)
    return p, u[2] + (u[2] - u[1]) / (r ** p - 1.0), r


def choose_case(choice, cases, dirs):
    """E1 or E4: given, or (auto) the one nearest each run's viscosity."""
    if choice != "auto":
        return choice
    picks = set()
    for case, d in zip(cases, dirs):
        mu = get(case, "fluid.viscosity", d, "--case auto")
        name = min(CASES, key=lambda c: abs(math.log(mu / CASES[c]["mu"])))
        if abs(math.log(mu / CASES[name]["mu"])) > math.log(1.2):
            warn(f"{d}: viscosity {mu:g} Pa s is not within 20 % of E1 or E4")
        info(f"case auto: {d}: fluid viscosity {mu:g} Pa s -> {name}")
        picks.add(name)
    if len(picks) > 1:
        raise ToolError("the runs mix E1 and E4; plot each case separately or give --case")
    return picks.pop()


def read_reference(ref_dir, case_name, kind, column):
    """[(name, t, y)] of the digitisations {case}_{kind}_*.csv; warns when there are none."""
    out = []
    for path in sorted(glob.glob(os.path.join(ref_dir, f"{case_name}_{kind}_*.csv"))):
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        try:
            t = [float(r["t_s"]) for r in rows]
            y = [float(r[column]) for r in rows]
        except (KeyError, ValueError, TypeError):
            warn(f"{path}: no usable columns t_s, {column}; skipped")
            continue
        name = os.path.basename(path)[len(f"{case_name}_{kind}_"):-len(".csv")]
        out.append((name, t, y))
    if not out:
        warn(f"no digitised curves {case_name}_{kind}_*.csv in {ref_dir}")
    return out


def analyse_run(run_dir, impact_gap):
    """Settling curves and results of one run."""
    case = read_case(run_dir)
    data = read_coupling(run_dir)
    pid = 0 if 0 in data else min(data)
    if len(data) > 1:
        warn(f"{run_dir}: {len(data)} particles; using id {pid}")
    p = data[pid]
    t, radius = p["time"], float(p["radius"][0])
    lower = get(case, "mesh.lower", run_dir, "the floor height z_floor")
    u, gap_d = -p["vz"], (p["z"] - radius - lower[2]) / (2.0 * radius)
    u_max, t_max = peak(t, u)
    h = mesh_spacing(case, run_dir)
    return {"dir": run_dir, "case": case, "label": run_label(case, run_dir),
            "loads": get(case, "coupling.loads", run_dir, "the series", required=False),
            "dt": get(case, "fluid.time.dt", run_dir, "the label", required=False),
            "h": None if h is None else float(np.prod(h)) ** (1.0 / 3.0),
            "t": t, "u": u, "gap_d": gap_d, "u_max": u_max, "t_max": t_max,
            "u_max_2": two_step_mean_peak(u),
            "t_impact": first_crossing(t, gap_d, impact_gap)}


def series_estimates(runs):
    """[(loads, [runs coarse to fine], p, u*, note)] for each load method with >= 3 sizes."""
    out = []
    for loads in sorted({r["loads"] for r in runs if r["h"] is not None and r["loads"]}):
        group = sorted((r for r in runs if r["loads"] == loads and r["h"] is not None),
                       key=lambda r: -r["h"])
        if len(group) < 3:
            continue
        if len({round(r["h"], 12) for r in group}) != len(group):
            out.append((loads, group, None, None, "several runs at one h: no series"))
            continue
        ratios = [group[k]["h"] / group[k + 1]["h"] for k in range(len(group) - 1)]
        fine = group[-3:]
        if abs(ratios[-1] / ratios[-2] - 1.0) > 0.02:
            out.append((loads, fine, None, None, "refinement ratio not constant"))
            continue
        p, u_star, r = richardson([g["h"] for g in fine], [g["u_max"] for g in fine])
        out.append((loads, fine, p, u_star,
                    f"r = {r:.3g}" if p is not None else "not monotone: no order"))
    return out


def fmt_time(t):  # an event time or 'not reached'
    return "not reached" if t is None else f"{t:.4g} s"


def print_table(head, rows, markdown):
    """Markdown table, or one 'key value; ...' line per row."""
    if rows and markdown:
        print("\n| " + " | ".join(head) + " |\n|" + "---|" * len(head))
    for row in rows:
        print("| " + " | ".join(row) + " |" if markdown
              else "  " + "; ".join(f"{k} {v}" for k, v in zip(head, row)))


def report(runs, series, case_name, impact_gap, refs, markdown):
    """Prints the results (Markdown tables with --table)."""
    ref = CASES[case_name]
    dev = lambda u: "-" if u is None else f"{100 * (u / ref['u_max'] - 1):+.2f}"  # noqa: E731
    print(f"ten Cate {case_name}: Table II u_max = {ref['u_max']} m/s, impact at about "
          f"{ref['t_impact']} s")
    print_table(("run", "h [mm]", "u_max [m/s]", "t(u_max) [s]", "vs Table II [%]",
                 "u_max of 2-step means [m/s]", "vs Table II [%]",
                 f"impact (gap/d < {impact_gap:g})"),
                [(r["label"], f"{r['h'] * 1e3:.4g}" if r["h"] else "-", f"{r['u_max']:.5g}",
                  f"{r['t_max']:.4g}", dev(r["u_max"]), f"{r['u_max_2']:.5g}",
                  dev(r["u_max_2"]), fmt_time(r["t_impact"])) for r in runs],
                markdown)
    print_table(("digitisation", f"impact (gap/d < {impact_gap:g})", "last point gap/d"),
                [(n, fmt_time(first_crossing(t, y, impact_gap)), f"{y[-1]:g} at {t[-1]:g} s")
                 for n, t, y in refs], markdown)
    print_table(("loads", "runs (coarse to fine)", "order p", "Richardson u_max [m/s]",
                 "vs Table II [%]", "note"),
                [(LOADS.get(loads, loads), ", ".join(g["label"] for g in group),
                  "-" if p is None else f"{p:.3g}", "-" if u is None else f"{u:.5g}", dev(u), note)
                 for loads, group, p, u, note in series], markdown)


def plot(runs, case_name, refs_vz, refs_hd, impact_gap, output):
    plt = import_pyplot()
    fig, (ax_u, ax_g) = plt.subplots(1, 2, figsize=(11.0, 4.4), dpi=120)
    for r in runs:
        ax_u.plot(r["t"], r["u"], "-", linewidth=1.4, label=r["label"])
        ax_g.plot(r["t"], r["gap_d"], "-", linewidth=1.4, label=r["label"])
    for ax, refs, sign in ((ax_u, refs_vz, -1.0), (ax_g, refs_hd, 1.0)):
        for k, (name, t, y) in enumerate(refs):
            ax.plot(t, [sign * v for v in y], "osd^v"[k % 5], color="0.3", markersize=4,
                    fillstyle="none", label=f"experiment ({name} digitisation)")
    u_ref = CASES[case_name]["u_max"]
    ax_u.axhline(u_ref, color="k", linestyle="--", linewidth=1.0,
                 label=f"Table II u_max = {u_ref} m/s")
    ax_g.axhline(impact_gap, color="0.5", linestyle=":", linewidth=1.0,
                 label=f"impact threshold {impact_gap:g}")
    ax_u.set_ylabel("settling velocity -v_z [m/s]")
    ax_g.set_ylabel("gap / d")
    for ax in (ax_u, ax_g):
        ax.set_xlabel("time [s]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    ax_g.set_ylim(bottom=0.0)
    fig.suptitle(f"ten Cate {case_name}: sphere settling onto the floor "
                 f"(mu = {CASES[case_name]['mu']} Pa s)")
    fig.tight_layout()
    fig.savefig(output)
    plt.close(fig)
    info(f"wrote {output}")


def main(argv=None):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", metavar="RUN_DIR", help="tumble output folder(s)")
    parser.add_argument("--case", choices=("E1", "E4", "auto"), default="auto")
    parser.add_argument("-o", "--output", help="PNG (default RUN_DIR/ten_cate_<case>.png of "
                        "the first run)")
    parser.add_argument("--table", action="store_true", help="results as Markdown tables")
    parser.add_argument("--impact-gap", type=float, default=0.1,
                        help="impact when gap/d falls below this (default 0.1)")
    parser.add_argument("--reference-dir", default=DEFAULT_REFERENCE,
                        help=f"digitised curves (default {DEFAULT_REFERENCE})")
    args = parser.parse_args(argv)
    try:
        runs = [analyse_run(d, args.impact_gap) for d in args.runs]
        case_name = choose_case(args.case, [r["case"] for r in runs], args.runs)
        labels = unique_labels([r["label"] for r in runs], [r["dt"] for r in runs],
                               [os.path.basename(os.path.normpath(d)) for d in args.runs])
        for r, lab in zip(runs, labels):
            r["label"] = lab
        refs_vz = read_reference(args.reference_dir, case_name, "vz", "vz_m_per_s")
        refs_hd = read_reference(args.reference_dir, case_name, "hd", "gap_over_d")
        series = series_estimates(runs)
        report(runs, series, case_name, args.impact_gap, refs_hd, args.table)
        output = args.output or os.path.join(args.runs[0], f"ten_cate_{case_name}.png")
        plot(runs, case_name, refs_vz, refs_hd, args.impact_gap, output)
    except ToolError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
