"""`kelp sample` against fields with known answers, in synthetic fluid.h5 files
(synthetic_fluid.py: lattice particles of spacing dp, Wendland kernel, h = sqrt(D) dp):
a hydrostatic tank (pressure rho0 g (H - z)), solid-body rotation (vorticity 2 Omega, 2D and
3D), a linear shear, a steady cellular vortex (vorticity -2 k^2 psi, convergence with dp), a
flat and a sloped free surface (elevation), at dp, dp/2 and dp/4; errors are printed against
dp. Then the plane output (HDF5 + XDMF), points with their own times, and the errors of bad
input (exit codes 1 and 4).

Bands: the vorticity is the curl of a gradient fitted exactly for every linear field
(sph/field_sampler.hpp), so for rotation and shear only float32 storage is left (7 digits);
Shepard interpolation of a linear field is exact where the kernel-weighted centroid of the
neighbours is the point (the interior of a lattice) and off by less than grad f times the
support 2h elsewhere; a lattice carries a free surface to within one spacing.

Run by ctest with Debian's python3: KELP_BIN comes from the environment."""
import os
import subprocess
import tempfile
import unittest

import h5py
import numpy as np

from synthetic_fluid import G, RHO0, lattice, write_fluid_h5

KELP = os.environ["KELP_BIN"]
DPS = (0.02, 0.01, 0.005)
L, H = 0.4, 0.2  # 2D tank: water [0, L] x [0, H]


def kelp(*args):
    return subprocess.run([KELP, *map(str, args)], capture_output=True, text=True, timeout=300)


class SampleCli(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def run_dir(self, name, dim, dp, pos, vel, p, **kw):
        d = os.path.join(self.dir, name)
        os.makedirs(d, exist_ok=True)
        write_fluid_h5(os.path.join(d, "fluid.h5"), dim, dp, pos, vel, p, **kw)
        return d

    def sample(self, d, pts, quantity, *extra):
        pf = os.path.join(d, "points.csv")
        np.savetxt(pf, pts, delimiter=",", header="x_m,y_m,z_m", comments="")
        r = kelp("sample", d, "--points", pf, "--quantity", quantity, *extra)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("wrote " + os.path.join(d, "sample_points.csv"), r.stdout)
        return np.genfromtxt(os.path.join(d, "sample_points.csv"), delimiter=",", names=True)

    def tank(self, dp, vel_of=None):
        pos = lattice(dp, (0, 0, 0), (L, 0, H), 2)
        vel = vel_of(pos) if vel_of else np.zeros_like(pos)
        return pos, vel, RHO0 * G * (H - pos[:, 2])

    def test_hydrostatic_pressure_converges(self):
        interior, surface = [], []
        # >= 2h from bed and surface at the coarsest dp, midway between lattice rows (where the
        # lattice is symmetric about the point: test_linear_shear samples between them).
        z_in = np.linspace(0.06, 0.14, 9)
        for dp in DPS:
            d = self.run_dir("hydro%g" % dp, 2, dp, *self.tank(dp))
            h = np.sqrt(2) * dp
            z_s = H - dp * np.array([0.25, 0.5, 1.0, 2.0])  # near the surface, in dp
            z = np.concatenate([z_in, z_s])
            pts = np.stack([np.full_like(z, 0.5 * L), 0 * z, z], axis=1)
            s = self.sample(d, pts, "pressure")
            err = np.abs(s["p_Pa"] - RHO0 * G * (H - z))
            interior.append(err[: len(z_in)].max() / (RHO0 * G * dp))
            surface.append(err[len(z_in):].max() / (RHO0 * G * dp))
            # Anywhere: off by less than |grad p| 2h.
            self.assertTrue(np.all(err < RHO0 * G * 2 * h), err)
        print("\nhydrostatic p: max |error| / (rho0 g dp) at dp =", DPS)
        print("  interior     ", ["%.2e" % e for e in interior])
        print("  within 2 dp of the surface", ["%.3f" % e for e in surface])
        # Interior: far below one rho0 g dp. What is left comes from the volumes V = m / rho,
        # which grow upwards with the hydrostatic density and shift the weighted centroid by
        # O(h^2 / (gamma B / rho0 g)): second order in dp.
        self.assertLess(max(interior), 0.01)
        order = np.log2(np.array(interior[:-1]) / np.array(interior[1:])) + 1
        self.assertTrue(np.all(order > 1.8), order)
        # Near the surface the one-sided kernel costs O(h): the absolute error falls with dp.
        self.assertLess(surface[2] * DPS[2], 0.5 * surface[0] * DPS[0])

    def test_solid_body_rotation_has_vorticity_two_omega(self):
        om = 1.3
        for dp in DPS:
            d = self.run_dir("rot%g" % dp, 2, dp, *self.tank(
                dp, lambda x: np.stack([om * (x[:, 2] - 0.1), 0 * x[:, 0],
                                        -om * (x[:, 0] - 0.2)], axis=1)))
            # Everywhere in the water, corners and surface included.
            xs, zs = np.meshgrid(np.linspace(0.002, L - 0.002, 9), np.linspace(0.002, H, 9))
            pts = np.stack([xs.ravel(), 0 * xs.ravel(), zs.ravel()], axis=1)
            s = self.sample(d, pts, "vorticity,velocity")
            self.assertTrue(np.all(np.isfinite(s["omega_y_1_s"])))
            np.testing.assert_allclose(s["omega_y_1_s"], 2 * om, rtol=1e-5)
            np.testing.assert_array_equal(s["omega_x_1_s"], 0)
            print("\nrotation 2D dp %g: max |omega_y - 2 Omega| / 2 Omega = %.1e" % (
                dp, np.abs(s["omega_y_1_s"] / (2 * om) - 1).max()))

    def test_solid_body_rotation_3d(self):
        om = np.array([0.3, -0.7, 1.1])
        for dp in (0.02, 0.01):
            pos = lattice(dp, (0, 0, 0), (0.12, 0.12, 0.1), 3)
            vel = np.cross(om, pos - [0.06, 0.06, 0.05])
            # Uniform volumes (p = 0): the box centre sees a symmetric lattice, u there is 0.
            d = self.run_dir("rot3d%g" % dp, 3, dp, pos, vel, np.zeros(len(pos)))
            pts = np.array([[0.06, 0.06, 0.05], [0.01, 0.02, 0.095], [0.11, 0.1, 0.003]])
            s = self.sample(d, pts, "vorticity,velocity")
            for k, c in enumerate("xyz"):
                np.testing.assert_allclose(s["omega_%s_1_s" % c], 2 * om[k], rtol=1e-5, atol=1e-6)
            np.testing.assert_allclose(
                [s["u_%s_m_s" % c][0] for c in "xyz"], [0, 0, 0], atol=1e-6)

    def test_linear_shear(self):
        gamma = 2.5
        interior = []
        for dp in DPS:
            d = self.run_dir("shear%g" % dp, 2, dp, *self.tank(
                dp, lambda x: np.stack([gamma * x[:, 2], 0 * x[:, 0], 0 * x[:, 0]], axis=1)))
            z = np.linspace(0.01, H - 0.25 * dp, 12)
            pts = np.stack([np.full_like(z, 0.5 * L), 0 * z, z], axis=1)
            s = self.sample(d, pts, "velocity,vorticity")
            np.testing.assert_allclose(s["omega_y_1_s"], gamma, rtol=1e-5)
            h = np.sqrt(2) * dp
            inner = (z > 2 * h) & (z < H - 2 * h)
            err = np.abs(s["u_x_m_s"] - gamma * z)
            self.assertTrue(np.all(err < gamma * 2 * h), err)
            interior.append(err[inner].max())
            print("\nshear dp %g: |u - gamma z| / (gamma dp) interior %.1e, near bed/surface "
                  "%.3f" % (dp, err[inner].max() / (gamma * dp), err.max() / (gamma * dp)))
        # Interior: these points lie anywhere between lattice rows, where the kernel sum over a
        # lattice is not centred on the point (aliasing of the discrete sum, a fixed fraction
        # of dp at a fixed h/dp that depends on where the point falls, under 1 % of it for
        # Wendland at h = sqrt(2) dp): a band in units of gamma dp.
        self.assertLess(max(interior[k] / (gamma * DPS[k]) for k in range(3)), 0.01)

    def test_cellular_vortex_vorticity_converges(self):
        k = 2 * np.pi / 0.2  # psi = sin(kx) sin(kz) / k^2 ...; omega_y = -2 sin(kx) sin(kz)
        errs = []
        for dp in DPS:
            def vel(x):
                sx, cx = np.sin(k * x[:, 0]), np.cos(k * x[:, 0])
                sz, cz = np.sin(k * x[:, 2]), np.cos(k * x[:, 2])
                return np.stack([sx * cz / k, 0 * sx, -cx * sz / k], axis=1)
            d = self.run_dir("cell%g" % dp, 2, dp, *self.tank(dp, vel))
            xs, zs = np.meshgrid(np.linspace(0.07, 0.33, 7), np.linspace(0.07, 0.13, 4))
            pts = np.stack([xs.ravel(), 0 * xs.ravel(), zs.ravel()], axis=1)
            s = self.sample(d, pts, "vorticity")
            exact = -2 * np.sin(k * pts[:, 0]) * np.sin(k * pts[:, 2])
            errs.append(np.abs(s["omega_y_1_s"] - exact).max())
        order = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
        print("\ncellular vortex: max |omega error| (peak 2) at dp =", DPS,
              ["%.2e" % e for e in errs], "order", ["%.2f" % o for o in order])
        self.assertTrue(np.all(order > 1.8), order)  # second order in dp

    def test_flat_and_sloped_free_surface(self):
        slope, z0 = 0.25, 0.15
        flat, sloped = [], []
        for dp in DPS:
            d = self.run_dir("flat%g" % dp, 2, dp, *self.tank(dp))
            x = np.linspace(0.1, 0.3, 5)
            s = self.sample(d, np.stack([x, 0 * x, 0 * x], axis=1), "elevation")
            flat.append(np.abs(s["surface_z_m"] - H).max() / dp)
            pos = lattice(dp, (0, 0, 0), (L, 0, H), 2)
            zs = z0 + slope * (pos[:, 0] - 0.2)
            pos = pos[pos[:, 2] < zs]
            d = self.run_dir("slope%g" % dp, 2, dp, pos, np.zeros_like(pos),
                             RHO0 * G * np.maximum(0, z0 + slope * (pos[:, 0] - 0.2) - pos[:, 2]))
            x = np.linspace(0.1, 0.3, 21)
            s = self.sample(d, np.stack([x, 0 * x, 0 * x], axis=1), "elevation")
            e = s["surface_z_m"] - (z0 + slope * (x - 0.2))
            sloped.append((np.abs(e).max() / dp, np.abs(e).mean() / dp))
        print("\nflat surface: max |eta error| / dp at dp =", DPS, ["%.4f" % e for e in flat])
        print("sloped surface (1:4): max, mean |eta error| / dp",
              ["%.3f, %.3f" % e for e in sloped])
        # Flat: the kernel sum of a full lattice half-space crosses 1/2 at its face to within
        # the sum's own discretisation error (S = 1 within 0.5 % inside).
        self.assertLess(max(flat), 0.02)
        # Sloped: within half a spacing (the staircase of the lattice), so the error in metres
        # falls with dp.
        self.assertLess(max(e[0] for e in sloped), 0.5)

    def test_surface_over_a_submerged_hole(self):
        # A body in the water whose particles fluid.h5 does not hold (a stem's envelope): a
        # hole x in [0.17, 0.23], z in [0.05, 0.15] under the surface H.
        dp = 0.01
        pos = lattice(dp, (0, 0, 0), (L, 0, H), 2)
        hole = (np.abs(pos[:, 0] - 0.2) < 0.03) & (pos[:, 2] > 0.05) & (pos[:, 2] < 0.15)
        pos = pos[~hole]
        d = self.run_dir("hole", 2, dp, pos, np.zeros_like(pos), RHO0 * G * (H - pos[:, 2]))
        pts = np.array([[0.2, 0, 0], [0.1, 0, 0]])
        top = self.sample(d, pts, "elevation")["surface_z_m"]
        bottom = self.sample(d, pts, "elevation", "--surface", "bottom")["surface_z_m"]
        # From the top: the surface, as beside the hole (the flat surface's band).
        self.assertLess(np.abs(top - H).max(), 0.02 * dp)
        # From the bottom (DualSPHysics' GaugeSwl): the column ends at the hole's floor.
        self.assertLess(abs(bottom[0] - 0.05), 0.5 * dp)
        self.assertLess(abs(bottom[1] - H), 0.02 * dp)
        r = kelp("sample", d, "--line", "0,0,0", "1,0,0", 3, "--surface", "middle")
        self.assertEqual(r.returncode, 1)
        self.assertIn("--surface: unknown scan 'middle'; allowed: top, bottom", r.stderr)

    def test_plane_writes_hdf5_and_xdmf(self):
        dp = 0.01
        om = 0.8
        d = self.run_dir("plane", 2, dp, *self.tank(
            dp, lambda x: np.stack([om * x[:, 2], 0 * x[:, 0], -om * x[:, 0]], axis=1)),
            times=(0.0, 0.5, 1.0))
        r = kelp("sample", d, "--plane", "0.05,0,0.02", "0.35,0,0.02", "0.05,0,0.18", 7, 5,
                 "--quantity", "pressure,vorticity,velocity", "--times", "0.5,1.0")
        self.assertEqual(r.returncode, 0, r.stderr)
        with h5py.File(os.path.join(d, "sample_plane.h5")) as f:
            np.testing.assert_allclose(f["sample/time"][:], [0.5, 1.0])
            pts = f["sample/points"][:]
            self.assertEqual(pts.shape, (5, 7, 3))
            np.testing.assert_allclose(pts[0, -1], [0.35, 0, 0.02])
            np.testing.assert_allclose(pts[-1, 0], [0.05, 0, 0.18])
            self.assertEqual(f["sample/velocity"].shape, (2, 5, 7, 3))
            np.testing.assert_allclose(f["sample/vorticity"][..., 1], 2 * om, rtol=1e-5)
            p = f["sample/pressure"][1]
            # The rows 4 dp and more from bed and surface: the interior band of
            # test_hydrostatic_pressure_converges.
            err = np.abs(p - RHO0 * G * (H - pts[..., 2]))[1:-1]
            self.assertLess(err.max(), 0.01 * RHO0 * G * dp)
            self.assertEqual(f["sample/pressure"].attrs["units"], "Pa")
        with open(os.path.join(d, "sample_plane.xmf")) as f:
            xmf = f.read()
        self.assertEqual(xmf.count("<Time "), 2)
        self.assertIn('TopologyType="2DSMesh" Dimensions="5 7"', xmf)
        self.assertIn("sample_plane.h5:/sample/vorticity", xmf)

    def test_points_with_their_own_times(self):
        dp = 0.01
        pos, _, p = self.tank(dp)
        d = os.path.join(self.dir, "timed")
        os.makedirs(d)
        # Frame k moves at u = k m/s (same field, different frames).
        write_fluid_h5(os.path.join(d, "fluid.h5"), 2, dp, pos, np.zeros_like(pos), p,
                       times=(0.0, 0.1, 0.2))
        with h5py.File(os.path.join(d, "fluid.h5"), "a") as f:
            v = f["fluid/velocity"]
            for k in range(3):
                v[k, :, 0] = float(k)
        pf = os.path.join(d, "p.csv")
        with open(pf, "w") as f:
            f.write("time_s,x_m,y_m,z_m\n0.2,0.2,0,0.1\n0.1,0.1,0,0.1\n0.0,0.3,0,0.05\n")
        r = kelp("sample", d, "--points", pf, "--quantity", "velocity")
        self.assertEqual(r.returncode, 0, r.stderr)
        s = np.genfromtxt(os.path.join(d, "sample_points.csv"), delimiter=",", names=True)
        order = np.argsort(s["point"])
        np.testing.assert_allclose(s["time_s"][order], [0.2, 0.1, 0.0])
        np.testing.assert_allclose(s["u_x_m_s"][order], [2, 1, 0], atol=1e-6)
        np.testing.assert_allclose(s["x_m"][order], [0.2, 0.1, 0.3])

    def test_bad_input_is_named(self):
        dp = 0.01
        d = self.run_dir("bad", 2, dp, *self.tank(dp), times=(0.0, 0.1))
        cases = [
            (("sample", d, "--line", "0,0,0", "1,0,0", 5, "--quantity", "speed"), 1,
             "unknown quantity 'speed'; allowed: velocity, pressure, vorticity, elevation"),
            (("sample", d), 1, "needs one of --points FILE, --line, --plane"),
            (("sample", d, "--line", "0,0", "1,0,0", 5), 1, "needs a point X,Y,Z"),
            (("sample", d, "--line", "0,0,0", "1,0,0", 1), 1, "--line N needs a whole number >= 2"),
            (("sample", d, "--line", "0,0,0", "1,0,0", 3, "--times", "7"), 1,
             "no frame near t = 7 s; the run's 2 frames span 0 to 0.1 s"),
            (("sample", d, "--line", "0,0,0", "1,0,0", 3, "--all", "--times", "0"), 1,
             "give --times or --all, not both"),
            (("sample", d, "--points", os.path.join(d, "none.csv")), 1, "cannot open"),
            (("sample", os.path.join(d, "nowhere"), "--line", "0,0,0", "1,0,0", 3), 4,
             "fluid.h5' does not exist"),
        ]
        for args, code, text in cases:
            r = kelp(*args)
            self.assertEqual(r.returncode, code, (args, r.stderr))
            self.assertIn(text, r.stderr, args)
        bad = os.path.join(d, "nohdr.csv")
        with open(bad, "w") as f:
            f.write("a,b\n1,2\n")
        r = kelp("sample", d, "--points", bad)
        self.assertEqual(r.returncode, 1)
        self.assertIn("needs a header line with the columns x_m,y_m,z_m", r.stderr)
        with h5py.File(os.path.join(d, "fluid.h5"), "a") as f:
            f.attrs["kernel"] = "gaussian"
        r = kelp("sample", d, "--line", "0,0,0", "1,0,0", 3)
        self.assertEqual(r.returncode, 4)
        self.assertIn("attribute 'kernel' is 'gaussian'; allowed: Wendland, CubicSpline", r.stderr)


if __name__ == "__main__":
    unittest.main()
