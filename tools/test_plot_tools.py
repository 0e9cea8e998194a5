#!/usr/bin/env python3
"""Self-test of tools/plot_ten_cate.py and tools/plot_dkt.py (unittest, a few seconds).

Builds synthetic run folders (coupling.csv + case.effective.toml) in a temporary directory from
curves whose answers are known in closed form, and checks what the tools extract: u_max and its
time, the impact time, the Richardson estimate, kissing and tumbling times, the terminal velocity
window, the drag-correlation terminal velocities, the PNGs, exit status 2 on a missing file or
column, the torn last line and the label fallback for a missing key. Reference data: none (the
Schiller-Naumann value at the DKT Galileo number of shared/reference/dkt.md is worked out by hand
below).

Usage:
    /usr/bin/python3 tools/test_plot_tools.py [-v]
"""

import contextlib
import io
import math
import os
import subprocess
import sys
import tempfile
import unittest

TOOLS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, TOOLS)
import plot_dkt as pdk  # noqa: E402
import plot_ten_cate as ptc  # noqa: E402
from plot_ten_cate import np  # noqa: E402

HEADER = "time,id,radius,x,y,z,vx,vy,vz,wx,wy,wz,fx,fy,fz,tx,ty,tz"


def write_case(folder, cells, refinements, lower, upper, mu, rho_f=970.0, loads="lebedev",
               rho_p=1120.0, dt=1e-3):
    """case.effective.toml as tumble writes it (only the keys the tools read); loads=None
    leaves out [coupling]."""
    os.makedirs(folder, exist_ok=True)
    text = (f'[mesh]\nkind = "box"\ncells = {list(cells)}\nlower = {list(lower)}\n'
            f'upper = {list(upper)}\nrefinements = {refinements}\n\n'
            f'[fluid]\ndensity = {rho_f!r}\nviscosity = {mu!r}\n\n[fluid.time]\ndt = {dt!r}\n\n'
            f'[dem]\ngravity = [0.0, 0.0, -9.81]\n\n[[dem.materials]]\nname = "p"\n'
            f'density = {rho_p!r}\n')
    if loads is not None:
        text += f'\n[coupling]\nloads = "{loads}"\n'
    with open(os.path.join(folder, "case.effective.toml"), "w") as f:
        f.write(text)


def write_csv(folder, t, particles, header=HEADER):
    """coupling.csv: particles = [(id, radius, x, y, z, vz)] with arrays over t (17 digits)."""
    cols = header.split(",")
    with open(os.path.join(folder, "coupling.csv"), "w") as f:
        f.write(header + "\n")
        for k, tk in enumerate(t):
            for pid, radius, x, y, z, vz in particles:
                val = {"time": tk, "id": pid, "radius": radius, "x": x[k], "y": y[k],
                       "z": z[k], "vz": vz[k]}
                f.write(",".join(f"{val.get(c, 0.0):.17g}" for c in cols) + "\n")


def settling(t, u_peak, tau, t_d, ramp):
    """u = u_peak tanh(t/tau) up to t_d, then times cos^2(pi (t - t_d) / (2 ramp)) to 0, and the
    distance fallen s(t) = integral of u (closed form)."""
    t = np.asarray(t, float)
    top = u_peak * math.tanh(t_d / tau)
    x = np.clip(t - t_d, 0.0, ramp)
    u = np.where(t <= t_d, u_peak * np.tanh(t / tau), top * np.cos(0.5 * math.pi * x / ramp) ** 2)
    s_d = u_peak * tau * math.log(math.cosh(t_d / tau))
    s = np.where(t <= t_d, u_peak * tau * np.log(np.cosh(np.minimum(t, t_d) / tau)),
                 s_d + top * (x / 2 + ramp / (2 * math.pi) * np.sin(math.pi * x / ramp)))
    return u, s


R_TC = 0.0075            # ten Cate sphere radius [m]
TAU, T_D, RAMP, DT_S = 0.25, 3.0, 0.8, 0.002
T_IMPACT = 3.5           # gap/d reaches 0.1 here (inside the deceleration ramp)


def ten_cate_run(folder, u_peak, cells=(10, 10, 16), refinements=3, loads="lebedev",
                 mu=0.373):
    """A run whose sphere reaches gap/d = 0.1 at T_IMPACT; returns the exact peak velocity."""
    write_case(folder, cells, refinements, (0.0, 0.0, 0.0), (0.1, 0.1, 0.16), mu, loads=loads)
    t = np.arange(0.0, 4.0 + 1e-12, DT_S)
    u, s = settling(t, u_peak, TAU, T_D, RAMP)
    z0 = R_TC + 0.1 * 2 * R_TC + settling([T_IMPACT], u_peak, TAU, T_D, RAMP)[1][0]
    n = len(t)
    write_csv(folder, t, [(0, R_TC, np.full(n, 0.05), np.full(n, 0.05), z0 - s, -u)])
    return u_peak * math.tanh(T_D / TAU)


def run_main(module, argv):
    """(status, stdout, stderr) of module.main(argv)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = module.main(argv)
    return status, out.getvalue(), err.getvalue()


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == b"\x89PNG\r\n\x1a\n"


class TenCateTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.refs = os.path.join(self.dir, "refs")
        os.makedirs(self.refs)
        with open(os.path.join(self.refs, "E1_vz_fake.csv"), "w") as f:
            f.write("t_s,vz_m_per_s\n0.5,-0.03\n1.5,-0.036\n")
        with open(os.path.join(self.refs, "E1_hd_fake.csv"), "w") as f:
            f.write("t_s,gap_over_d\n0,8\n1,0.3\n2,0.05\n")

    def tearDown(self):
        self.tmp.cleanup()

    def test_peak_impact_label_table_and_png(self):
        run = os.path.join(self.dir, "e1_run")
        exact = ten_cate_run(run, 1.05 * 0.0360)  # 5 % above Table II
        r = ptc.analyse_run(run, 0.1)
        # The samples next to the peak differ by delta = u (pi DT_S / (2 RAMP))^2 = 1.5e-5 u;
        # the parabola vertex moves the peak by at most delta / 4.
        self.assertAlmostEqual(r["u_max"] / exact, 1.0, delta=4e-6)
        self.assertLessEqual(abs(r["t_max"] - T_D), DT_S)
        # Linear interpolation of gap/d: error ~ DT_S^2 / 8 |u'| / u ~ 1e-6 s.
        self.assertAlmostEqual(r["t_impact"], T_IMPACT, delta=1e-5)
        self.assertEqual(r["label"], "AP1 80x80x128")
        self.assertAlmostEqual(r["h"], 1.25e-3, delta=1e-15)
        png = os.path.join(self.dir, "tc.png")
        status, out, err = run_main(ptc, [run, "--table", "-o", png,
                                          "--reference-dir", self.refs])
        self.assertEqual(status, 0, err)
        self.assertIn("-> E1", err)  # auto: mu = 0.373 Pa s
        self.assertIn("| AP1 80x80x128 |", out)
        self.assertIn("| +5.00 |", out)
        self.assertIn("| 3.5 s |", out)
        # Digitisation "fake": gap/d = 0.3 at 1 s, 0.05 at 2 s -> 0.1 at 1.8 s.
        self.assertIn("| fake | 1.8 s |", out)
        self.assertTrue(is_png(png))

    def test_auto_picks_e4_and_mixing_is_an_error(self):
        e4 = os.path.join(self.dir, "e4")
        e1 = os.path.join(self.dir, "e1")
        ten_cate_run(e4, 0.12, mu=0.058)
        ten_cate_run(e1, 0.036)
        status, _, err = run_main(ptc, [e4, "-o", os.path.join(self.dir, "e4.png"),
                                        "--reference-dir", self.refs])
        self.assertEqual(status, 0, err)
        self.assertIn("-> E4", err)
        status, _, err = run_main(ptc, [e4, e1, "--reference-dir", self.refs])
        self.assertEqual(status, 2)
        self.assertIn("mix E1 and E4", err)

    def test_peak_vertex(self):
        # Samples of the parabola u = 2 - 50 (t - 0.1234)^2: the vertex is exact, the largest
        # sample (t = 0.12) is 50 * 0.0034^2 = 5.8e-4 too low.
        t = np.arange(0.0, 0.3, 0.01)
        u_max, t_max = ptc.peak(t, 2.0 - 50.0 * (t - 0.1234) ** 2)
        self.assertAlmostEqual(u_max, 2.0, delta=1e-12)
        self.assertAlmostEqual(t_max, 0.1234, delta=1e-12)

    def test_two_step_mean_peak(self):
        # A smooth plateau 0.0350 plus an alternation +-0.0005 (a period-2 mode): the plain peak
        # is the upper envelope 0.0355, the mean of two consecutive samples removes the mode
        # exactly (each pair holds one + and one -), leaving the plateau.
        u = 0.0350 + 0.0005 * (-1.0) ** np.arange(200)
        self.assertAlmostEqual(ptc.peak(np.arange(200) * 0.01, u)[0], 0.0355, delta=1e-12)
        self.assertAlmostEqual(ptc.two_step_mean_peak(u), 0.0350, delta=1e-12)
        # A straight rise to 1 at the last sample: the last pair's mean, 1 - slope/2.
        self.assertAlmostEqual(ptc.two_step_mean_peak(np.linspace(0.0, 1.0, 11)), 0.95,
                               delta=1e-12)

    def test_richardson_closed_form(self):
        # u_h = u* + C h^p, ratio r = 1.7: the formulas of the docstring recover p and u*.
        u_star, c, p = 0.0355, -2.0, 1.5
        h = [4e-3, 4e-3 / 1.7, 4e-3 / 1.7 ** 2]
        pe, ue, r = ptc.richardson(h, [u_star + c * x ** p for x in h])
        self.assertAlmostEqual(r, 1.7, delta=1e-12)
        self.assertAlmostEqual(pe, p, delta=1e-8)
        self.assertAlmostEqual(ue / u_star, 1.0, delta=1e-12)
        self.assertIsNone(ptc.richardson(h, [1.0, 2.0, 1.5])[0])  # not monotone

    def test_mesh_series_from_runs(self):
        # Three AP1 runs, h = 5, 2.5, 1.25 mm, peaks u* + C h^2; one AP2 run (not a series).
        u_star, c = 0.0360, -40.0
        dirs = []
        for n, h in ((5, 5e-3), (10, 2.5e-3), (20, 1.25e-3)):
            dirs.append(os.path.join(self.dir, f"ap1_{n}"))
            ten_cate_run(dirs[-1], u_star + c * h * h, cells=(n, n, 8 * n // 5), refinements=2)
        dirs.append(os.path.join(self.dir, "ap2"))
        ten_cate_run(dirs[-1], 0.035, loads="staircase")
        runs = [ptc.analyse_run(d, 0.1) for d in dirs]
        series = ptc.series_estimates(runs)
        self.assertEqual(len(series), 1)
        loads, group, p, ue, _ = series[0]
        self.assertEqual(loads, "lebedev")
        self.assertEqual([g["label"] for g in group],
                         ["AP1 20x20x32", "AP1 40x40x64", "AP1 80x80x128"])
        # Each peak carries the same relative bias (< 4e-6, see above): p is unchanged and
        # u* is off by the bias only.
        self.assertAlmostEqual(p, 2.0, delta=1e-3)
        self.assertAlmostEqual(ue / u_star, 1.0, delta=1e-5)
        status, out, err = run_main(ptc, dirs + ["--table", "-o", os.path.join(self.dir, "s.png"),
                                                 "--reference-dir", self.refs])
        self.assertEqual(status, 0, err)
        self.assertIn("| AP1 | AP1 20x20x32, AP1 40x40x64, AP1 80x80x128 | 2 |", out)

    def test_torn_last_line_is_skipped(self):
        run = os.path.join(self.dir, "torn")
        ten_cate_run(run, 0.036)
        n = len(ptc.read_coupling(run)[0]["time"])
        with open(os.path.join(run, "coupling.csv"), "a") as f:
            f.write("4.002,0,0.0075,0.05,0.0")  # a killed run stops mid-line
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            data = ptc.read_coupling(run)
        self.assertEqual(len(data[0]["time"]), n)
        self.assertIn("torn last line", err.getvalue())

    def test_missing_key_falls_back_to_folder_name(self):
        run = os.path.join(self.dir, "no_coupling_table")
        ten_cate_run(run, 0.036, loads=None)
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            label = ptc.run_label(ptc.read_case(run), run)
        self.assertEqual(label, "no_coupling_table")
        self.assertIn("no key coupling.loads", err.getvalue())

    def test_missing_column_and_file_give_status_2(self):
        run = os.path.join(self.dir, "no_vz")
        write_case(run, (1, 1, 1), 0, (0, 0, 0), (1, 1, 1), 0.373)
        t = np.linspace(0.0, 1.0, 5)
        write_csv(run, t, [(0, 0.1, t, t, t, t)], header=HEADER.replace(",vz", ""))
        status, _, err = run_main(ptc, [run])
        self.assertEqual(status, 2)
        self.assertIn("no column(s) vz", err)
        # As a program (the exit status the shell sees), both tools:
        empty = os.path.join(self.dir, "empty")
        os.makedirs(empty)
        for tool, args in (("plot_ten_cate.py", [run]), ("plot_dkt.py", [empty]),
                           ("plot_dkt.py", ["--single", empty])):
            proc = subprocess.run([sys.executable, os.path.join(TOOLS, tool)] + args,
                                  capture_output=True, text=True, timeout=60)
            self.assertEqual(proc.returncode, 2, proc.stderr)
            self.assertIn("error:", proc.stderr)


D_DKT = 1.0 / 600.0      # DKT sphere diameter [m] (1/6 cm)


class DktTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def pair_run(self, folder):
        """Leading id 0, trailing id 1. Gap g(t) = g0 (1 - t/t_c) down to g_min (< 0: DEM
        overlap); the line of centres turns from theta0 at omega after t_c, so the trailing
        sphere passes below the leading one at t_c + (pi/2 - theta0)/omega."""
        write_case(folder, (64, 64, 256), 0, (0, 0, 0), (0.01, 0.01, 0.04), 1e-3, rho_f=1000.0,
                   rho_p=1140.0)
        r = D_DKT / 2
        self.g0, self.t_c, g_min, theta0, omega = 0.8 * D_DKT, 0.3, -0.005 * D_DKT, 0.05, 10.0
        t = np.arange(0.0, 0.6 + 1e-12, 1e-3)
        rho = 2 * r + np.maximum(self.g0 * (1 - t / self.t_c), g_min)
        theta = theta0 + omega * np.maximum(t - self.t_c, 0.0)
        xc, zc = 0.005, 0.033 - 0.05 * t
        dx, dz = rho * np.sin(theta) / 2, rho * np.cos(theta) / 2
        y = np.full(len(t), 0.005)
        z0, z1 = zc - dz, zc + dz
        write_csv(folder, t, [(0, r, xc - dx, y, z0, np.gradient(z0, t)),
                              (1, r, xc + dx, y, z1, np.gradient(z1, t))])
        self.g_min, self.t_tumble = g_min, self.t_c + (math.pi / 2 - theta0) / omega

    def test_kissing_and_tumbling(self):
        run = os.path.join(self.dir, "pair")
        self.pair_run(run)
        r = pdk.analyse_pair(run, kiss_gap=0.05)
        self.assertEqual(r["trail"], 1)
        # The gap is linear in t before t_c, so interpolation is exact up to round-off.
        self.assertAlmostEqual(r["t_kiss"], self.t_c * (1 - 0.05 * D_DKT / self.g0), delta=1e-9)
        self.assertAlmostEqual(r["min_gap"], self.g_min, delta=1e-12)
        # dz = rho cos(theta) has no curvature where it crosses 0: linear interpolation ~exact.
        self.assertAlmostEqual(r["t_tumble"], self.t_tumble, delta=1e-6)
        # Default threshold h/2 with h = 0.01 m / 64.
        r = pdk.analyse_pair(run)
        self.assertAlmostEqual(r["threshold"], 0.5 * 0.01 / 64, delta=1e-15)
        self.assertAlmostEqual(r["t_kiss"], self.t_c * (1 - r["threshold"] / self.g0),
                               delta=1e-9)
        png = os.path.join(self.dir, "dkt.png")
        status, out, err = run_main(pdk, [run, "-o", png])
        self.assertEqual(status, 0, err)
        self.assertIn("trailing sphere id 1", out)
        self.assertTrue(is_png(png))

    def test_one_particle_in_pair_mode_is_status_2(self):
        run = os.path.join(self.dir, "one")
        write_case(run, (1, 1, 1), 0, (0, 0, 0), (1, 1, 1), 1e-3)
        t = np.linspace(0.0, 1.0, 5)
        write_csv(run, t, [(0, 0.1, t, t, t, t)])
        status, _, err = run_main(pdk, [run])
        self.assertEqual(status, 2)
        self.assertIn("needs particles 0 and 1", err)

    def test_correlations(self):
        # By hand, DKT (dkt.md, SI): Ar = rho_f (rho_p - rho_f) g d^3 / mu^2
        #   = 1000 * 140 * 9.81 * (1/600)^3 / (1e-3)^2 = 6358.33 (Ga = sqrt(Ar) = 79.74).
        # Schiller-Naumann: C_D Re^2 = 24 Re (1 + 0.15 Re^0.687) = (4/3) Ar = 8477.78, so
        #   Re (1 + 0.15 Re^0.687) = 353.241. At Re = 84.75: 84.75 (1 + 0.15 * 20.797) = 353.200;
        #   at Re = 84.80: 84.80 (1 + 0.15 * 20.809) = 353.517; interpolating: Re = 84.7565,
        #   U_t = Re mu / (rho_f d) = 84.7565 * 1e-3 / (1000 / 600) = 0.050854 m/s.
        table = {row[0]: row for row in pdk.correlation_table(1000.0, 1140.0, 1e-3, 9.81, D_DKT)}
        _, re, cd, ut, ok = table["Schiller-Naumann"]
        self.assertAlmostEqual(re, 84.7565, delta=1e-3)  # the hand value's interpolation error
        self.assertAlmostEqual(ut, 0.050854, delta=1e-6)
        ar = 1000.0 * 140.0 * 9.81 * D_DKT ** 3 / 1e-6
        for name, re, cd, ut, ok in table.values():
            self.assertAlmostEqual(cd * re * re / (4.0 / 3.0 * ar), 1.0, delta=1e-12, msg=name)
            # dkt.md: an isolated sphere settles at about 5.0-5.1 cm/s; the correlations
            # spread by about 2 % around that.
            self.assertTrue(0.0500 < ut < 0.0515, f"{name}: {ut}")
            self.assertTrue(ok, name)
        # Stokes limit: Re = Ar / 18 (1 - 0.15 Re^0.687 + ...) for Ar -> 0.
        re = pdk.terminal_reynolds(pdk.CORRELATIONS["Schiller-Naumann"][0], 1e-6)
        self.assertAlmostEqual(re / (1e-6 / 18), 1.0, delta=1e-4)

    def test_wall_factor(self):
        # Creeping-flow limit against the exact factor of Haberman & Sayre (1958) for a sphere on
        # a tube's axis (Happel & Brenner, Low Reynolds number hydrodynamics, eq. 7-4.39):
        # Di Felice's fit reproduces it to 0.8 % up to lam = 0.2 (0.34 % at lam = 0.05).
        def haberman_sayre(lam):
            return ((1 - 2.105 * lam + 2.0865 * lam ** 3 - 1.7068 * lam ** 5
                     + 0.72603 * lam ** 6) / (1 - 0.75857 * lam ** 5))
        for lam in (0.05, 0.1, 0.15, 0.2):
            self.assertAlmostEqual(pdk.wall_factor(lam, 0.0) / haberman_sayre(lam), 1.0,
                                   delta=0.008, msg=lam)
        # By hand, the DKT box (d / W = 1/6) at Re = 84.59: alpha = (3.3 + 7.190) / 9.459 =
        # 1.10901, (5/6) / (1 - 0.055) = 0.881834, ln 0.881834 = -0.125749, so the factor is
        # exp(-0.139457) = 0.86983.
        self.assertAlmostEqual(pdk.wall_factor(1.0 / 6.0, 84.59), 0.86983, delta=2e-5)
        self.assertEqual(pdk.wall_factor(0.0, 30.0), 1.0)  # no walls
        with self.assertRaises(pdk.ToolError):
            pdk.wall_factor(1.0, 10.0)

    def test_single_terminal_window(self):
        # u = U (1 - exp(-t/tau)) until the sphere is 2 d above the floor (t_f), then it stops
        # within 10 ms; the window is the last quarter of [0, t_f].
        run = os.path.join(self.dir, "single")
        write_case(run, (16, 16, 64), 2, (0, 0, 0), (0.01, 0.01, 0.04), 1e-3, rho_f=1000.0,
                   rho_p=1140.0)
        r, u_t, tau, stop, z0 = D_DKT / 2, 0.0509, 0.02, 0.01, 0.0316
        t = np.arange(0.0, 0.7 + 1e-12, 1e-3)
        t_f = (z0 - r - 2 * D_DKT) / u_t + tau  # exp(-t_f / tau) ~ 1e-12 is neglected
        u_f = u_t * (1 - math.exp(-t_f / tau))
        z_f = z0 - u_t * (t_f - tau * (1 - math.exp(-t_f / tau)))
        late = np.maximum(t - t_f, 0.0)
        u = np.where(t <= t_f, u_t * (1 - np.exp(-t / tau)), u_f * np.exp(-late / stop))
        z = np.where(t <= t_f, z0 - u_t * (t - tau * (1 - np.exp(-t / tau))),
                     z_f - u_f * stop * (1 - np.exp(-late / stop)))
        n = len(t)
        write_csv(run, t, [(0, r, np.full(n, 0.005), np.full(n, 0.005), z, -u)])
        s = pdk.analyse_single(run)
        self.assertLessEqual(abs(s["window"][1] - t_f), 1e-3)  # one sample
        self.assertAlmostEqual(s["window"][0], 0.75 * s["window"][1], delta=1e-12)
        # In the window exp(-t/tau) < exp(-20): the mean is U to round-off.
        self.assertAlmostEqual(s["u_terminal"] / u_t, 1.0, delta=1e-8)
        self.assertAlmostEqual(s["ga"], 79.739, delta=1e-3)
        png = os.path.join(self.dir, "single.png")
        status, out, err = run_main(pdk, ["--single", run, "-o", png])
        self.assertEqual(status, 0, err)
        self.assertIn("| Schiller-Naumann | 84.76 |", out)
        # 1 cm box: d / W = 1/6 and d / (2 W / sqrt(pi)) = 0.14771.
        self.assertAlmostEqual(s["blockage"][0], 1.0 / 6.0, delta=1e-12)
        self.assertAlmostEqual(s["blockage"][1], math.sqrt(math.pi) / 12.0, delta=1e-12)
        self.assertIn("0.1667 (D = W, the inscribed tube) .. 0.1477", out)
        self.assertTrue(is_png(png))


if __name__ == "__main__":
    unittest.main()
