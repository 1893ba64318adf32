"""Readers and derived series (kelp_post.io, posture, series) on a synthetic run."""

import math
import tempfile
import unittest
from pathlib import Path

import numpy as np

import synthetic
from kelp_post import io, posture, series
from kelp_post.io import PostError


class IoTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.run_dir = Path(cls.tmp.name) / "run"
        cls.t = synthetic.make_run(cls.run_dir, amplitude=0.03, freq=0.5, f0=0.4,
                                   end_time=4.0, extra_stems=("stem_b",))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_layout(self):
        run = io.load_run(self.run_dir)
        self.assertEqual(run.attrs["case_name"], "synthetic_cantilever")
        self.assertEqual(list(run.stems), ["stem", "stem_b"])
        s = run.stem("stem")
        self.assertEqual(s.nodes.shape, (self.t.size, 21, 3))
        self.assertEqual(s.quaternion.shape, (self.t.size, 20, 4))
        self.assertEqual(int(s.attr("segments")), 20)
        np.testing.assert_allclose(np.linalg.norm(s.quaternion, axis=2), 1.0)

    def test_derived_series(self):
        # tip x = A sin(w t) (phi1(L) = 1), tip z = L; total Fx = f0 L cos(w t).
        s = io.load_run(self.run_dir).stem()
        t, v = series.stem_series(s)
        w = 2 * math.pi * 0.5
        np.testing.assert_allclose(v["dx"], 0.03 * np.sin(w * t), atol=1e-12)
        np.testing.assert_allclose(v["dz"], 0.0, atol=1e-12)
        np.testing.assert_allclose(v["fx"], 0.4 * 0.25 * np.cos(w * t), atol=1e-12)
        tab = io.stem_table(s)
        np.testing.assert_allclose(tab.get("tip_z_m"), 0.25)
        np.testing.assert_allclose(tab.get("force_x_n"), v["fx"])  # case-insensitive

    def test_source_columns(self):
        src = io.Source(self.run_dir, "stem_b")
        t, x = src.series("x_m")  # from stem_b_tip.csv
        np.testing.assert_allclose(x, 0.03 * np.sin(math.pi * t), atol=1e-9)
        with self.assertRaises(PostError) as e:
            src.series("eta_m")
        self.assertIn("eta_m", str(e.exception))

    def test_ambiguous_gauge_column(self):
        d = Path(self.tmp.name) / "two_gauges"
        synthetic.make_run(d, end_time=1.0)
        for g in ("g1", "g2"):
            synthetic.write_csv(d / f"gauge_{g}.csv", {"time_s": self.t, "eta_m": self.t * 0})
        with self.assertRaises(PostError) as e:
            io.Source(d).series("eta_m")
        self.assertIn("ambiguous", str(e.exception))
        io.Source(d / "gauge_g2.csv").series("eta_m")  # the file itself is fine

    def test_posture_frames(self):
        t = np.arange(0, 4.001, 0.01)
        a, b = posture.window(t, period=1.0)
        self.assertAlmostEqual(a, 3.0)
        self.assertAlmostEqual(b, 4.0)
        idx = posture.frames(t, a, b, 5)
        np.testing.assert_allclose(t[idx], [3.0, 3.25, 3.5, 3.75, 4.0], atol=1e-9)
        alpha = posture.fade(idx.size)
        self.assertTrue(alpha[0] < alpha[-1] == 1.0)
        with self.assertRaises(PostError):
            posture.window(t, 5.0, 6.0)


if __name__ == "__main__":
    unittest.main()
