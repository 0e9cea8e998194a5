#!/usr/bin/env python3
"""Drafting, kissing and tumbling of two spheres (Glowinski et al. 2001): plot tumble runs.

Pair mode (RUN_DIR ...): reads OUTDIR/coupling.csv (`time,id,radius,x,y,z,vx,vy,vz,...`, SI
units) and OUTDIR/case.effective.toml of each run and plots the vertical velocity v_z and the
height z of spheres 0 and 1 against t (trailing sphere = the higher initial z: solid line;
leading: dashed; one colour per run). It prints and marks on the plot
  - kissing: the first time the gap |x_0 - x_1| - (R_0 + R_1) falls below h/2 (h = the finest
    element edge of the [mesh] box; 0.05 d when the mesh is unknown, about h/2 at the seed
    resolution d/h = 10.7), linearly interpolated; --kiss-gap X sets X d instead. Why h/2: the
    element flags follow element centres, so each discrete sphere surface is known to about
    h/2 only, and a thinner gap is contact as far as the FBM resolves it; the DEM contact
    (gap < 0) follows. The minimum gap and its time are printed too;
  - tumbling: the first time the trailing sphere's z drops below the leading one's.
Single mode (--single RUN_DIR): the leading sphere run alone (the lowest initial z if the run
has several). Plots its settling velocity -v_z and the terminal velocities of the drag
correlations of shared/reference/drag.md, each from C_D(Re) Re^2 = (4/3) Ar,
Ar = rho_f (rho_p - rho_f) g d^3 / mu^2 (solved by bisection in log Re: C_D Re^2 grows with Re),
U_t = Re mu / (rho_f d). The run's terminal velocity is the mean of -v_z over the last quarter
of the time span in which the sphere is more than 2 d above the floor ([mesh] lower z; the
floor slows a sphere down from a few diameters on); the change over that window is printed as a
check that it is terminal. rho_f, mu: [fluid]; g: |[dem] gravity|; rho_p: [[dem.materials]]
density (the first, or --particle-density).
The box walls slow the sphere down: each correlation's U_t is also given times the wall factor
of Di Felice (1996), f = ((1 - lam) / (1 - 0.33 lam))^alpha, alpha = (3.3 + 0.085 Re) /
(1 + 0.1 Re) (a sphere on the axis of a tube, lam = d / D, 0.08 < lam < 0.7, any Re up to about
200; Re of the unbounded U_t). The box's cross-section is a square of side W, not a tube: the
two ends of the range are D = W (the inscribed tube: the stronger correction) and D = 2 W /
sqrt(pi) (the tube of equal area). W = the narrower horizontal side of the [mesh] box.

Reference data: shared/reference/dkt.md (set-up, Galileo number 79.7, isolated sphere about
5.0-5.1 cm/s) and drag.md (the correlations, coded in CORRELATIONS).

Usage:
    python3 tools/plot_dkt.py RUN_DIR [RUN_DIR ...] [-o PNG] [--kiss-gap X]
    python3 tools/plot_dkt.py --single RUN_DIR [-o PNG] [--particle-density RHO]
Default PNG: RUN_DIR/dkt.png (pair) or RUN_DIR/dkt_single.png. A missing file or column gives
exit status 2. If the first python3 on PATH has no matplotlib, it re-runs with /usr/bin/python3.
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_ten_cate as common  # noqa: E402  (also re-runs with /usr/bin/python3 if needed)
from plot_ten_cate import ToolError, get, np  # noqa: E402

PROG = "plot_dkt.py"
TERMINAL_FLOOR_GAP = 2.0   # diameters: samples closer to the floor are not terminal
TERMINAL_FRACTION = 0.25   # the last quarter of the free-settling time span


def _cgw(re):
    w = math.log10(re)
    if re <= 20.0:
        return 24.0 / re * (1.0 + 0.1315 * re ** (0.82 - 0.05 * w))
    return 24.0 / re * (1.0 + 0.1935 * re ** 0.6305)


# name: (C_D(Re), range of Re) from shared/reference/drag.md; where it names none: 2e5 (the
# drag crisis), and Clift-Grace-Weber's two pieces (0.01, 260] only.
CORRELATIONS = {
    "Schiller-Naumann": (lambda re: 24.0 / re * (1.0 + 0.15 * re ** 0.687), (0.0, 1000.0)),
    "Clift-Gauvin": (lambda re: 24.0 / re * (1.0 + 0.15 * re ** 0.687)
                     + 0.42 / (1.0 + 42500.0 * re ** -1.16), (0.0, 2e5)),
    "Brown-Lawler": (lambda re: 24.0 / re * (1.0 + 0.150 * re ** 0.681)
                     + 0.407 / (1.0 + 8710.0 / re), (0.0, 2e5)),
    "Cheng": (lambda re: 24.0 / re * (1.0 + 0.27 * re) ** 0.43
              + 0.47 * (1.0 - math.exp(-0.04 * re ** 0.38)), (0.0, 2e5)),
    "Clift-Grace-Weber": (_cgw, (0.01, 260.0)),
}


def terminal_reynolds(cd, ar):
    """Re with C_D(Re) Re^2 = (4/3) Ar, by bisection on log Re in [1e-8, 1e7]."""
    target = 4.0 / 3.0 * ar
    lo, hi = math.log(1e-8), math.log(1e7)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        re = math.exp(mid)
        if cd(re) * re * re < target:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-15:
            break
    return math.exp(0.5 * (lo + hi))


def wall_factor(lam, re):
    """U_t(tube) / U_t(unbounded) of a sphere on a tube's axis, lam = d / D (Di Felice 1996,
    Int. J. Multiphase Flow 22, 527-533). Re -> 0 gives the creeping-flow exponent 3.3, which
    matches Haberman & Sayre's exact factor to about 1 % for lam <= 0.2; Re -> inf gives 0.85."""
    if not 0.0 <= lam < 1.0:
        raise ToolError(f"wall factor: d / D = {lam:g} is not in [0, 1)")
    alpha = (3.3 + 0.085 * re) / (1.0 + 0.1 * re)
    return ((1.0 - lam) / (1.0 - 0.33 * lam)) ** alpha


def box_blockage(case, run_dir, d):
    """(d / W, d / (2 W / sqrt(pi))) of the [mesh] box's narrower horizontal side W; None if the
    case names no box."""
    lower = get(case, "mesh.lower", run_dir, "the wall factor", required=False)
    upper = get(case, "mesh.upper", run_dir, "the wall factor", required=False)
    if lower is None or upper is None:
        return None
    w = min(upper[0] - lower[0], upper[1] - lower[1])
    return d / w, d / (2.0 * w / math.sqrt(math.pi))


def correlation_table(rho_f, rho_p, mu, g, d):
    """[(name, Re, C_D, U_t, in range)] of every correlation."""
    ar = rho_f * (rho_p - rho_f) * g * d ** 3 / mu ** 2
    out = []
    for name, (cd, (lo, hi)) in CORRELATIONS.items():
        re = terminal_reynolds(cd, ar)
        out.append((name, re, cd(re), re * mu / (rho_f * d), lo < re <= hi))
    return out


def kiss_threshold(case, run_dir, d, kiss_gap):
    """(gap [m], how it was chosen) below which the pair counts as kissing."""
    if kiss_gap is not None:
        return kiss_gap * d, f"{kiss_gap:g} d (--kiss-gap)"
    h = common.mesh_spacing(case, run_dir)
    if h is None:
        return 0.05 * d, "0.05 d (mesh size unknown)"
    return 0.5 * min(h), f"h/2 = {0.5 * min(h):.4g} m"


def analyse_pair(run_dir, kiss_gap=None):
    """Curves, trailing id, kissing and tumbling of one two-sphere run."""
    case = common.read_case(run_dir)
    data = common.read_coupling(run_dir)
    if 0 not in data or 1 not in data:
        raise ToolError(f"{run_dir}/coupling.csv: needs particles 0 and 1 (has ids "
                        f"{sorted(data)}); use --single for one sphere")
    t, i0, i1 = np.intersect1d(data[0]["time"], data[1]["time"], return_indices=True)
    if len(t) == 0:
        raise ToolError(f"{run_dir}/coupling.csv: particles 0 and 1 share no output time")
    p = {k: {c: v[idx] for c, v in data[k].items()} for k, idx in ((0, i0), (1, i1))}
    trail = 0 if p[0]["z"][0] > p[1]["z"][0] else 1
    lead = 1 - trail
    dist = np.sqrt(sum((p[0][c] - p[1][c]) ** 2 for c in ("x", "y", "z")))
    gap = dist - (p[0]["radius"] + p[1]["radius"])
    d = 2.0 * float(p[lead]["radius"][0])
    threshold, how = kiss_threshold(case, run_dir, d, kiss_gap)
    k = int(np.argmin(gap))
    return {"dir": run_dir, "label": common.run_label(case, run_dir),
            "dt": get(case, "fluid.time.dt", run_dir, "the label", required=False),
            "t": t, "p": p, "trail": trail, "lead": lead, "gap": gap,
            "threshold": threshold, "how": how,
            "t_kiss": common.first_crossing(t, gap, threshold),
            "min_gap": float(gap[k]), "t_min_gap": float(t[k]),
            "t_tumble": common.first_crossing(t, p[trail]["z"] - p[lead]["z"], 0.0)}


def plot_pairs(runs, output):
    plt = common.import_pyplot()
    fig, (ax_v, ax_z) = plt.subplots(1, 2, figsize=(11.0, 4.4), dpi=120)
    for n, r in enumerate(runs):
        colour = f"C{n % 10}"
        for pid, style, role in ((r["trail"], "-", "trailing"), (r["lead"], "--", "leading")):
            q = r["p"][pid]
            lab = f"{r['label']}: sphere {pid} ({role})"
            ax_v.plot(r["t"], q["vz"], style, color=colour, linewidth=1.3, label=lab)
            ax_z.plot(r["t"], q["z"], style, color=colour, linewidth=1.3, label=lab)
            for key, marker in (("t_kiss", "o"), ("t_tumble", "x")):
                if r[key] is not None:
                    ax_z.plot([r[key]], [np.interp(r[key], r["t"], q["z"])], marker,
                              color=colour, markersize=6)
        if r["t_kiss"] is not None:
            for ax in (ax_v, ax_z):
                ax.axvline(r["t_kiss"], color=colour, linestyle=":", linewidth=1.0)
                ax.text(r["t_kiss"], 0.98, " kissing", color=colour, fontsize=7, va="top",
                        transform=ax.get_xaxis_transform())
    ax_v.set_ylabel("vertical velocity v_z [m/s]")
    ax_z.set_ylabel("height z [m]")
    for ax, where in ((ax_v, "best"), (ax_z, "lower left")):
        ax.set_xlabel("time [s]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc=where)
    fig.suptitle("drafting, kissing and tumbling (dotted line, dots: kissing; crosses: "
                 "tumbling, trailing sphere below the leading one)")
    fig.tight_layout()
    fig.savefig(output)
    plt.close(fig)
    common.info(f"wrote {output}")


def analyse_single(run_dir, particle_density=None):
    """Settling curve, terminal velocity and the correlation table of a one-sphere run."""
    case = common.read_case(run_dir)
    data = common.read_coupling(run_dir)
    pid = min(data, key=lambda k: data[k]["z"][0])
    if len(data) > 1:
        common.warn(f"{run_dir}: {len(data)} particles; using the leading one, id {pid}")
    q = data[pid]
    t, u, radius = q["time"], -q["vz"], float(q["radius"][0])
    d = 2.0 * radius
    rho_f = get(case, "fluid.density", run_dir, "the drag correlations")
    mu = get(case, "fluid.viscosity", run_dir, "the drag correlations")
    g = math.sqrt(sum(c * c for c in get(case, "dem.gravity", run_dir, "Ar")))
    if particle_density is None:
        mats = get(case, "dem.materials", run_dir, "the particle density")
        if not mats or "density" not in mats[0]:
            raise ToolError(f"{run_dir}: no [[dem.materials]] density; give --particle-density")
        if len(mats) > 1:
            common.warn(f"{run_dir}: {len(mats)} materials; using the first one's density")
        particle_density = mats[0]["density"]
    lower = get(case, "mesh.lower", run_dir, "the floor height", required=False)
    free = np.ones(len(t), bool)
    if lower is not None:
        free = (q["z"] - radius - lower[2]) > TERMINAL_FLOOR_GAP * d
        free &= np.cumprod(free).astype(bool)  # up to the first approach to the floor
    if free.sum() < 2:
        raise ToolError(f"{run_dir}: fewer than 2 samples more than {TERMINAL_FLOOR_GAP:g} d "
                        "above the floor")
    blockage = box_blockage(case, run_dir, d)
    tf = t[free]
    t_a = tf[-1] - TERMINAL_FRACTION * (tf[-1] - tf[0])
    window = free & (t >= t_a)
    uw = u[window]
    return {"dir": run_dir, "t": t, "u": u, "pid": pid, "d": d,
            "window": (float(t_a), float(tf[-1])), "u_terminal": float(uw.mean()),
            "drift": float((uw[-1] - uw[0]) / uw.mean()),
            "table": correlation_table(rho_f, particle_density, mu, g, d),
            "ga": math.sqrt(rho_f * (particle_density - rho_f) * g * d ** 3) / mu,
            "blockage": blockage}


def wall_range(s, re, ut):
    """(U_t f(d/W), U_t f(d/D_A)): the wall-corrected terminal velocity's range, or None."""
    if s["blockage"] is None:
        return None
    return tuple(ut * wall_factor(lam, re) for lam in s["blockage"])


def report_single(s):
    print(f"{s['dir']}: sphere {s['pid']}, d = {s['d']:.6g} m, Galileo number "
          f"{s['ga']:.4g}; terminal velocity (mean of -v_z over t = {s['window'][0]:.4g}-"
          f"{s['window'][1]:.4g} s) {s['u_terminal']:.5g} m/s, change over the window "
          f"{100 * s['drift']:+.2f} %")
    if abs(s["drift"]) > 0.01:
        common.warn("the velocity still changes by more than 1 % over the window: not terminal")
    if s["blockage"] is None:
        common.warn(f"{s['dir']}: no [mesh] lower/upper: no wall correction")
    else:
        print(f"wall factor (Di Felice 1996) for d / D = {s['blockage'][0]:.4g} (D = W, the "
              f"inscribed tube) .. {s['blockage'][1]:.4g} (D = 2 W / sqrt(pi), equal area)")
    print("| correlation | Re | C_D | U_t [m/s] | run / U_t - 1 [%] | U_t x wall factor [m/s] "
          "| run / (U_t x wall factor) - 1 [%] | Re in range |\n|---|---|---|---|---|---|---|---|")
    for name, re, cd, ut, ok in s["table"]:
        wr = wall_range(s, re, ut)
        walls = ("- | -" if wr is None else
                 f"{wr[0]:.5g} .. {wr[1]:.5g} | {100 * (s['u_terminal'] / wr[1] - 1):+.2f} .. "
                 f"{100 * (s['u_terminal'] / wr[0] - 1):+.2f}")
        print(f"| {name} | {re:.4g} | {cd:.4g} | {ut:.5g} | "
              f"{100 * (s['u_terminal'] / ut - 1):+.2f} | {walls} | {'yes' if ok else 'no'} |")


def plot_single(s, output):
    plt = common.import_pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.4), dpi=120)
    ax.plot(s["t"], s["u"], "-", color="k", linewidth=1.4, label=f"run: sphere {s['pid']}")
    ax.axvspan(*s["window"], color="0.88", zorder=0,
               label=f"terminal window: {s['u_terminal']:.4g} m/s")
    for n, (name, re, cd, ut, ok) in enumerate(s["table"]):
        ax.axhline(ut, color=f"C{n}", linestyle="--", linewidth=1.0,
                   label=f"{name}: {ut:.4g} m/s (Re {re:.3g})")
        wr = wall_range(s, re, ut)
        if wr is not None and name == "Clift-Grace-Weber":
            ax.axhspan(wr[0], wr[1], color=f"C{n}", alpha=0.25,
                       label=f"{name} x wall factor (Di Felice): {wr[0]:.4g}-{wr[1]:.4g} m/s")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("settling velocity -v_z [m/s]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower center")
    ax.set_title(f"single sphere settling: {os.path.basename(os.path.normpath(s['dir']))}")
    fig.tight_layout()
    fig.savefig(output)
    plt.close(fig)
    common.info(f"wrote {output}")


def report_pair(r):
    t0 = r["p"][r["trail"]]["z"][0]
    print(f"{r['dir']}: trailing sphere id {r['trail']} (initial z {t0:.6g} m), leading id "
          f"{r['lead']}; kissing (gap < {r['how']}) at "
          f"{common.fmt_time(r['t_kiss'])}; minimum gap {r['min_gap']:.4g} m "
          f"({r['min_gap'] / (2 * r['p'][r['lead']]['radius'][0]):.3g} d) at "
          f"{r['t_min_gap']:.4g} s; tumbling (trailing z below leading z) at "
          f"{common.fmt_time(r['t_tumble'])}")


def main(argv=None):
    common.PROG = PROG
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="*", metavar="RUN_DIR", help="two-sphere run folder(s)")
    parser.add_argument("--single", metavar="RUN_DIR", help="one-sphere run: terminal velocity")
    parser.add_argument("-o", "--output", help="PNG to write")
    parser.add_argument("--kiss-gap", type=float, help="kissing threshold in diameters")
    parser.add_argument("--particle-density", type=float, help="rho_p [kg/m^3] (--single)")
    args = parser.parse_args(argv)
    if bool(args.single) == bool(args.runs):
        parser.error("give either RUN_DIR(s) or --single RUN_DIR")
    try:
        if args.single:
            s = analyse_single(args.single, args.particle_density)
            report_single(s)
            plot_single(s, args.output or os.path.join(args.single, "dkt_single.png"))
        else:
            runs = [analyse_pair(d, args.kiss_gap) for d in args.runs]
            names = [os.path.basename(os.path.normpath(d)) for d in args.runs]
            labels = common.unique_labels([r["label"] for r in runs], [r["dt"] for r in runs],
                                          names)
            for r, lab in zip(runs, labels):
                r["label"] = lab
            for r in runs:
                report_pair(r)
            plot_pairs(runs, args.output or os.path.join(args.runs[0], "dkt.png"))
    except ToolError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
