"""Compare: alignment and error metrics (kelp_post.metrics)."""

import math
import unittest

import numpy as np

import synthetic  # noqa: F401
from kelp_post import metrics
from kelp_post.io import PostError

W = 2 * math.pi  # 1 Hz
T = np.arange(0, 10.0, 0.001)  # ten whole periods, 1 kHz sampling


def by_name(cmp):
    return dict(cmp.metrics())


class MetricsTest(unittest.TestCase):
    def test_scaled_sine(self):
        # run y = sin(wt), reference 0.8 sin(wt): e = 0.2 sin(wt) over whole periods, so
        # RMSE = 0.2/sqrt(2) = 0.141421, MAE = 0.2 * 2/pi = 0.127324,
        # run max/min/p2p = 1, -1, 2; reference 0.8, -0.8, 1.6.
        m = by_name(metrics.compare(T, np.sin(W * T), T, 0.8 * np.sin(W * T), "none"))
        self.assertAlmostEqual(m["rmse"], 0.2 / math.sqrt(2), places=5)
        self.assertAlmostEqual(m["mae"], 0.4 / math.pi, places=5)
        for k, v in (("run_max", 1.0), ("run_min", -1.0), ("run_p2p", 2.0),
                     ("ref_max", 0.8), ("ref_min", -0.8), ("ref_p2p", 1.6)):
            self.assertAlmostEqual(m[k], v, places=5, msg=k)
        self.assertEqual(m["samples"], T.size)

    def test_shifted_sine_unaligned(self):
        # reference sin(w(t - d)) with d = 0.05 s, delta = w d: sin(a) - sin(a - delta)
        # = 2 sin(delta/2) cos(a - delta/2), an error sine of amplitude 2 sin(delta/2):
        # RMSE = sqrt(2) sin(delta/2) = 0.221232, MAE = (4/pi) sin(delta/2) = 0.199161.
        d = 0.05
        delta = W * d
        m = by_name(metrics.compare(T, np.sin(W * T), T, np.sin(W * (T - d)), "none"))
        self.assertAlmostEqual(m["rmse"], math.sqrt(2) * math.sin(delta / 2), places=4)
        self.assertAlmostEqual(m["mae"], 4 / math.pi * math.sin(delta / 2), places=4)
        self.assertAlmostEqual(m["run_p2p"], 2.0, places=5)
        self.assertAlmostEqual(m["ref_p2p"], 2.0, places=5)

    def test_shifted_sine_aligned(self):
        # The reference lags by d = 0.05 s: its value at t_r belongs to the run at t_r - d,
        # so the alignment shift is s = -d; with it the error vanishes.
        d = 0.05
        ref = np.sin(W * (T - d))
        for align in ("xcorr", f"shift={-d}"):
            cmp = metrics.compare(T, np.sin(W * T), T, ref, align)
            self.assertAlmostEqual(cmp.shift, -d, delta=5e-4, msg=align)  # half a sample
            m = by_name(cmp)
            self.assertLess(m["rmse"], 2e-3, msg=align)

    def test_xcorr_partial_decaying_reference(self):
        # A decaying 1.3 Hz oscillation; the reference covers [1, 6] s on another step and
        # lags by 0.1 s (expected shift -0.1 s). Peaks one period apart compete, so the
        # search is limited to under half a period.
        t = np.arange(0, 8, 0.005)
        tr = np.arange(1, 6, 0.002)

        def sig(x):
            return np.sin(1.3 * W * x) * np.exp(-0.1 * x)
        s = metrics.xcorr_shift(t, sig(t), tr, sig(tr - 0.1), max_shift=0.3)
        self.assertAlmostEqual(s, -0.1, delta=1e-4)

    def test_reference_on_other_times_is_interpolated(self):
        tr = np.arange(0, 10.0, 0.0037)
        m = by_name(metrics.compare(T, np.sin(W * T), tr, np.sin(W * tr), "none"))
        self.assertLess(m["rmse"], 1e-4)

    def test_parse_align(self):
        self.assertEqual(metrics.parse_align("shift=0.25"), ("shift", 0.25))
        with self.assertRaises(PostError):
            metrics.parse_align("lag")

    def test_no_overlap(self):
        with self.assertRaises(PostError):
            metrics.compare(T, np.sin(T), T + 100, np.sin(T), "none")


if __name__ == "__main__":
    unittest.main()
