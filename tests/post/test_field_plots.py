"""kelp-post's field figures (sensu, vorticity, render), the overlays (stokes, several
spectra) and posture --measured, on a synthetic stem-in-waves run (synthetic.make_wave_run:
a known wave and vortex in fluid.h5, a known sway in results.h5; the fluid sampled by the
real `kelp sample`). Each figure is checked to be drawn from the data: its artists hold the
computed arrays, its axes and colour ranges come from them, and the computed arrays agree
with the synthetic fields.

Needs KELP_BIN (the kelp program), set by ctest."""

import math
import os
import tempfile
import unittest
from pathlib import Path

import numpy as np

import synthetic
from kelp_post import field, plotting, spectrum, stokes
from kelp_post.io import load_run, read_csv

from test_cli import PNG_MAGIC, kelp_post

KELP = os.environ.get("KELP_BIN")
T, DEPTH, A_WAVE, DP = 1.4, 0.35, 0.03, 0.01
GAMMA, CORE = 0.02, 0.04  # the vortex on the tip (make_wave_run's defaults)


def wave_velocity(x, z, t):
    k = stokes.wavenumber(T, DEPTH)
    w = 2 * math.pi / T
    return A_WAVE * w * np.cosh(k * z) / np.sinh(k * DEPTH) * np.cos(k * x - w * t)


def vortex_u(x, z, cx, cz):
    rx, rz = x - cx, z - cz
    r2 = rx * rx + rz * rz
    return GAMMA / (2 * math.pi) * (1 - np.exp(-r2 / CORE ** 2)) / r2 * rz


def kernel_variance(h, dim=2):
    """Per-axis second moment of the Wendland kernel of smoothing length h in 2D or 3D."""
    r = np.linspace(0, 2 * h, 20001)
    q = r / h
    w = (1 - q / 2) ** 4 * (2 * q + 1) * r ** (dim - 1)
    return np.trapz(r * r * w, r) / np.trapz(w, r) / dim


@unittest.skipUnless(KELP and os.access(KELP, os.X_OK), "KELP_BIN (the kelp program) not set")
class FieldPlots(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.run_dir = Path(cls.tmp.name) / "waves"
        cls.t, cls.peak = synthetic.make_wave_run(cls.run_dir, dp=DP, period=T, depth=DEPTH,
                                                  wave_amplitude=A_WAVE)
        cls.stem = load_run(cls.run_dir).stem()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def ok(self, *args):
        r = kelp_post(*args)
        self.assertEqual(r.returncode, 0, f"kelp-post {' '.join(map(str, args))}\n{r.stderr}")
        return r

    def assertPng(self, path):
        data = Path(path).read_bytes()
        self.assertTrue(data.startswith(PNG_MAGIC), path)
        self.assertGreater(len(data), 5000, f"{path} is (nearly) empty")

    def test_sensu(self):
        sn = field.sensu(KELP, self.run_dir, self.stem, self.t[-1] - T, None)
        self.assertEqual(sn.time.size, 21)
        # The fluid at the segment centres is the synthetic wave plus the vortex, to the
        # interpolation's smoothing of the vortex (its velocity peaks at 0.08 m/s).
        tips = sn.nodes[:, -1]
        exact = (wave_velocity(sn.centres[..., 0], sn.centres[..., 2], sn.time[:, None])
                 + vortex_u(sn.centres[..., 0], sn.centres[..., 2], tips[:, None, 0],
                            tips[:, None, 2]))
        self.assertLess(np.abs(sn.u_fluid[..., 0] - exact).max(), 0.003)
        np.testing.assert_array_equal(sn.u_stem, self.stem.velocity[np.searchsorted(
            self.stem.time, sn.time - 1e-9)])
        np.testing.assert_array_equal(sn.forward, sn.u_stem[:, -1, 0] >= 0)
        self.assertTrue(sn.forward.any() and (~sn.forward).any())
        fig = plotting.plot_sensu(sn)
        axes = fig.axes
        rel = sn.relative
        for ax, sel in ((axes[0], sn.forward), (axes[1], ~sn.forward)):
            lc = ax.collections[0]
            np.testing.assert_array_equal(lc.get_array(), rel[sel].ravel())
            segments = self.stem.nodes.shape[1] - 1
            self.assertEqual(len(lc.get_segments()), sel.sum() * segments)
            lo, hi = ax.get_xlim()
            self.assertLessEqual(lo, sn.nodes[..., 0].min())
            self.assertGreaterEqual(hi, sn.nodes[..., 0].max())
            self.assertLess(hi - lo, 1.25 * np.ptp(sn.nodes[..., 0]))
            vmin, vmax = lc.get_clim()
            self.assertAlmostEqual(vmax, np.abs(rel).max())
            self.assertAlmostEqual(vmin, -np.abs(rel).max())
        r = self.ok("sensu", self.run_dir, "--period", T, "--kelp", KELP)
        self.assertIn("21 instants", r.stdout)
        self.assertPng(self.run_dir / "sensu_stem.png")

    def test_vorticity(self):
        t = float(self.t[10])
        planes = field.vorticity_planes(KELP, self.run_dir, self.stem, [t])
        p = planes[0]
        self.assertAlmostEqual(p.time, t)
        j = int(np.argmin(np.abs(self.stem.time - t)))
        np.testing.assert_array_equal(p.nodes, self.stem.nodes[j])
        # The peak: Gamma / (pi rc^2) smoothed by the kernel (a Gaussian of variance rc^2/2
        # per axis convolved with the kernel's s^2): Gamma / (pi (rc^2 + 2 s^2)).
        s2 = kernel_variance(math.sqrt(2) * DP)
        expect = GAMMA / (math.pi * (CORE ** 2 + 2 * s2))
        w = np.nan_to_num(p.omega_y, nan=-np.inf)
        jz, ix = np.unravel_index(np.argmax(w), w.shape)
        self.assertAlmostEqual(w[jz, ix] / expect, 1.0, delta=0.01)
        tip = self.stem.nodes[j, -1]
        self.assertLess(math.hypot(p.x[ix] - tip[0], p.z[jz] - tip[2]), DP)
        # Above the surface: no value.
        self.assertTrue(np.isnan(p.omega_y[-1]).all())
        fig = plotting.plot_vorticity(planes)
        ax = fig.axes[0]
        mesh = ax.collections[0]
        vmax = np.nanmax(np.abs(p.omega_y))
        self.assertEqual(mesh.get_clim(), (-vmax, vmax))
        np.testing.assert_array_equal(np.ma.filled(mesh.get_array(), np.nan).ravel(),
                                      p.omega_y.ravel())
        np.testing.assert_array_equal(ax.lines[0].get_xdata(), p.nodes[:, 0])
        self.assertEqual(ax.get_xlim(), (p.x[0], p.x[-1]))
        r = self.ok("vorticity", self.run_dir, "--period", T, "--kelp", KELP)
        self.assertIn("postures: flow and stem together at t =", r.stdout)
        self.assertPng(self.run_dir / "vorticity_stem.png")

    def test_render(self):
        r = field.render(KELP, self.run_dir, self.stem, T, 5)
        np.testing.assert_allclose(r.phase, np.arange(5) / 5, atol=1e-9)
        k = stokes.wavenumber(T, DEPTH)
        for i, t in enumerate(r.time):
            exact = DEPTH + A_WAVE * np.cos(k * r.x - 2 * math.pi / T * t)
            inner = (r.x > r.x[0] + 0.03) & (r.x < r.x[-1] - 0.03)  # 2h from the ends
            self.assertLess(np.abs(r.surface[i] - exact)[inner].max(), 0.05 * DP)
        fig = plotting.plot_render(r)
        self.assertEqual(len(fig.axes), 5)
        for i, ax in enumerate(fig.axes):
            np.testing.assert_array_equal(ax.lines[0].get_ydata(), r.surface[i])
            np.testing.assert_array_equal(ax.lines[1].get_xdata(), r.nodes[i, :, 0])
            self.assertEqual(ax.get_xlim(), (r.x[0], r.x[-1]))
            lo, hi = ax.get_ylim()
            self.assertEqual(lo, 0.0)
            self.assertGreater(hi, np.nanmax(r.surface))
            self.assertLess(hi, 1.1 * np.nanmax(r.surface))
        self.ok("render", self.run_dir, "--period", T, "--phases", 5, "--kelp", KELP)
        self.assertPng(self.run_dir / "render_stem.png")

    def test_field_errors(self):
        no_fluid = Path(self.tmp.name) / "stem_only"
        synthetic.make_run(no_fluid, end_time=1.0)
        for args, text in (
                (("sensu", no_fluid, "--kelp", KELP), "fluid.h5 not found"),
                (("render", self.run_dir, "--period", T, "--phases", 0, "--kelp", KELP),
                 "--phases must be at least 1"),
                (("render", self.run_dir, "--period", 50, "--kelp", KELP),
                 "shorter than one period of 50 s"),
                (("render", self.run_dir, "--period", T, "--phases", 40, "--kelp", KELP),
                 "40 phases need 40 distinct fluid frames")):
            r = kelp_post(*args)
            self.assertEqual(r.returncode, 2, (args, r.stderr))
            self.assertIn(text, r.stderr)
            self.assertNotIn("Traceback", r.stderr)


@unittest.skipUnless(KELP and os.access(KELP, os.X_OK), "KELP_BIN (the kelp program) not set")
class VorticitySlices(unittest.TestCase):
    """vorticity --heights on a 3D run: a still, upright stem at the origin inside a vertical
    Lamb-Oseen vortex (omega_z peak Gamma / (pi rc^2)) in a 3D lattice block of water."""

    def test_xy_slice_shows_the_vortex_around_the_stem(self):
        from synthetic_fluid import RHO0, G, lattice, write_fluid_h5
        with tempfile.TemporaryDirectory() as tmp:
            d = Path(tmp) / "vortex3d"
            t = synthetic.make_run(d, amplitude=0.0, freq=1.0, end_time=0.2, dt=0.1)
            dp = 0.01
            pos = lattice(dp, (-0.12, -0.12, 0), (0.12, 0.12, 0.1), 3)
            r2 = pos[:, 0] ** 2 + pos[:, 1] ** 2 + 1e-30
            ut = GAMMA / (2 * math.pi) * (1 - np.exp(-r2 / CORE ** 2)) / r2
            vel = np.stack([-ut * pos[:, 1], ut * pos[:, 0], 0 * ut], axis=1)
            write_fluid_h5(d / "fluid.h5", 3, dp, pos, vel, RHO0 * G * (0.1 - pos[:, 2]),
                           times=t)
            stem = load_run(d).stem()
            slices = field.vorticity_slices(KELP, d, stem, [0.1], [0.05], half_width=0.1)
            self.assertEqual(len(slices), 1)
            s = slices[0]
            self.assertEqual((s.time, s.height), (0.1, 0.05))
            self.assertEqual(s.stem_xy, (0.0, 0.0))
            expect = GAMMA / (math.pi * (CORE ** 2 + 2 * kernel_variance(math.sqrt(3) * dp, 3)))
            j, i = np.unravel_index(np.nanargmax(s.omega_z), s.omega_z.shape)
            self.assertAlmostEqual(s.omega_z[j, i] / expect, 1.0, delta=0.01)
            self.assertLess(math.hypot(s.x[i], s.y[j]), dp)
            fig = plotting.plot_vorticity_slices(slices)
            ax = fig.axes[0]
            vmax = np.nanmax(np.abs(s.omega_z))
            self.assertEqual(ax.collections[0].get_clim(), (-vmax, vmax))
            self.assertEqual((ax.lines[0].get_xdata()[0], ax.lines[0].get_ydata()[0]), (0, 0))
            self.assertEqual(ax.get_xlim(), (s.x[0], s.x[-1]))
            r = kelp_post("vorticity", d, "--times", 0.1, "--heights", 0.05, "--kelp", KELP)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertTrue((d / "vorticity_xy_stem.png").read_bytes().startswith(PNG_MAGIC))
            # A 2D run has no xy slices.
            d2 = Path(tmp) / "waves2d"
            synthetic.make_wave_run(d2, periods=0.5)
            r = kelp_post("vorticity", d2, "--times", 0.0, "--heights", 0.1, "--kelp", KELP)
            self.assertEqual(r.returncode, 2)
            self.assertIn("xy slices (--heights) need a 3D run", r.stderr)


class Overlays(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.root = Path(cls.tmp.name)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def gauges(self, name, height, shift):
        """A run directory with Stokes gauges (crest at t = shift)."""
        d = self.root / name
        d.mkdir()
        t = np.arange(0, 8 * T, 0.01)
        ph = (t - shift) / T
        synthetic.write_csv(d / "gauge_eta.csv", {
            "time_s": t, "surface_z_m": DEPTH + stokes.eta(ph, height, T, DEPTH)})
        synthetic.write_csv(d / "gauge_u.csv", {
            "time_s": t, "vx_m_s": stokes.velocity(ph, height, T, DEPTH, 0.175)})
        return d

    def test_stokes_overlay(self):
        a = self.gauges("a", 0.09, 0.3)
        b = self.gauges("b", 0.08, 0.9)
        gauges = ("--eta-gauge", "eta", "--u-gauge", "u")
        r = kelp_post("stokes", a, b, "--labels", "fine,coarse", "--period", T, "--height",
                      0.09, "--depth", DEPTH, "--u-z", 0.175, "--out", self.root, *gauges)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("fine: 7 cycles", r.stdout)
        self.assertIn("crest at t/T = 0.214 moved to 0", r.stdout)
        png = (self.root / "stokes_eta_u.png").read_bytes()
        self.assertTrue(png.startswith(PNG_MAGIC) and len(png) > 5000)
        # The figure from the data: run 'a' is exact Stokes, so after moving its crest to
        # phase 0 its curves lie on the theory's.
        from kelp_post import cli
        fig_rows = []
        orig = plotting.plot_stokes

        def capture(rows, theory, title=""):
            fig_rows.append((rows, theory))
            return orig(rows, theory, title)
        plotting.plot_stokes = capture
        try:
            cli.main(["stokes", str(a), str(b), "--period", str(T), "--height", "0.09",
                      "--depth", str(DEPTH), "--u-z", "0.175", "--out", str(self.root),
                      *gauges])
        finally:
            plotting.plot_stokes = orig
        rows, theory = fig_rows[0]
        (la, pa, ea, ua), (lb, pb, eb, ub) = rows
        np.testing.assert_allclose(ea, stokes.eta(pa, 0.09, T, DEPTH), atol=0.01 * 0.09)
        np.testing.assert_allclose(ua, stokes.velocity(pa, 0.09, T, DEPTH, 0.175),
                                   atol=0.01 * np.abs(ua).max())
        self.assertAlmostEqual(np.ptp(eb) / np.ptp(ea), 0.08 / 0.09, delta=0.02)
        fig = orig(rows, theory)
        ax = fig.axes[0]
        np.testing.assert_array_equal(ax.lines[0].get_ydata(), ea)
        np.testing.assert_array_equal(ax.lines[2].get_ydata(), theory[1])
        lo, hi = ax.get_ylim()
        self.assertLess(lo, min(ea.min(), theory[1].min()))
        span = max(ea.max(), theory[1].max()) - min(ea.min(), theory[1].min())
        self.assertLess(hi - lo, 1.3 * span)
        r = kelp_post("stokes", a, "--period", T, "--height", 0.09, "--depth", DEPTH,
                      "--u-z", 0.175, "--eta-gauge", "eta", "--u-gauge", "u_mid")
        self.assertEqual(r.returncode, 2)
        self.assertIn("gauge 'u_mid' not found", r.stderr)
        self.assertIn("(gauges there: eta, u)", r.stderr)

    def test_force_spectra_overlay(self):
        runs = []
        for name, f0 in (("s1", 0.5), ("s2", 1.0)):
            d = self.root / name
            synthetic.make_run(d, freq=1.0, end_time=10.0, f0=f0)
            runs.append(d)
        r = kelp_post("spectrum", *runs, "--column", "force_x_N", "--period", 1.0, "--labels",
                      "f0 0.5,f0 1.0", "--out", self.root)
        self.assertEqual(r.returncode, 0, r.stderr)
        png = (self.root / "spectra_force_x_N.png").read_bytes()
        self.assertTrue(png.startswith(PNG_MAGIC) and len(png) > 5000)
        from kelp_post.io import Source
        specs = [spectrum.amplitude_spectrum(*Source(d).series("force_x_N"), 1.0, "none")
                 for d in runs]
        fig = plotting.plot_spectra(specs, ["a", "b"], "force_x_N", " [N]")
        ax = fig.axes[0]
        for line, f0 in zip(ax.lines, (0.5, 1.0)):
            y = line.get_ydata()
            # force_x = sum over segments of (f0 L / n) cos(wt) = f0 L cos(wt): peak f0 L at 1 Hz
            self.assertAlmostEqual(y.max(), f0 * 0.25, delta=1e-3 * f0)
            self.assertAlmostEqual(line.get_xdata()[y.argmax()], 1.0)
        lo, hi = ax.get_xlim()
        self.assertEqual(lo, 0)
        self.assertGreater(hi, 1.0)
        self.assertLess(hi, 5.0 + 1e-9)
        r = kelp_post("spectrum", *runs, "--column", "force_x_N", "--labels", "one")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--labels has 1 names for 2 sources", r.stderr)

    def test_posture_measured_rings(self):
        d = self.root / "post"
        synthetic.make_run(d, amplitude=0.02, freq=1.0, end_time=2.0)
        meas = synthetic.write_csv(self.root / "measured.csv", {
            "time_s": np.array([0.0, 0.25, 0.5]), "x_m": np.array([0.0, 0.019, 0.0]),
            "z_m": np.array([0.25, 0.249, 0.25])})
        r = kelp_post("posture", d, "--measured", meas)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue((d / "posture_stem.png").read_bytes().startswith(PNG_MAGIC))
        stem = load_run(d).stem()
        tab = read_csv(meas)
        fig = plotting.plot_posture(stem, [0, 25, 50], "xz", (tab.get("x_m"), tab.get("z_m")),
                                    "", "measured tip")
        rings = [l for l in fig.axes[0].lines if l.get_label() == "measured tip"]
        self.assertEqual(len(rings), 1)
        np.testing.assert_array_equal(rings[0].get_xdata(), tab.get("x_m"))
        self.assertEqual(rings[0].get_markerfacecolor(), "none")
        r = kelp_post("posture", d, "--measured", meas, "--reference-tips", meas)
        self.assertEqual(r.returncode, 2)
        self.assertIn("--measured and --reference-tips exclude each other", r.stderr)


if __name__ == "__main__":
    unittest.main()
