"""Phase averaging (kelp_post.phase)."""

import math
import unittest

import numpy as np

import synthetic  # noqa: F401
from kelp_post import phase
from kelp_post.io import PostError

PERIOD = 1.6


def cycle(phi):
    """The known cycle, phi = t/T in [0, 1)."""
    return 0.3 + np.sin(2 * math.pi * phi) + 0.4 * np.cos(4 * math.pi * phi + 0.3)


class PhaseTest(unittest.TestCase):
    def setUp(self):
        rng = np.random.default_rng(7)
        self.t = np.arange(0, 40 * PERIOD, 0.004)
        self.noise = 0.05
        self.y = cycle(self.t / PERIOD) + rng.normal(0, self.noise, self.t.size)

    def test_period_recovers_cycle(self):
        b = phase.boundaries_from_period(self.t, PERIOD)
        avg = phase.phase_average(self.t, self.y, b, bins=40)
        self.assertEqual(avg.n_cycles, 39)  # the last cycle ends after the final sample
        # mean of 39 noisy cycles: standard error 0.05/sqrt(39) = 0.008; allow 4 of them
        np.testing.assert_allclose(avg.mean, cycle(avg.phase), atol=0.032)
        np.testing.assert_allclose(avg.std, self.noise, rtol=0.5)
        self.assertTrue(np.all(avg.min <= avg.mean) and np.all(avg.max >= avg.mean))

    def test_crossings_recover_cycle(self):
        # Cycles from the zero up-crossings of a clean reference sin(2 pi t/T): the
        # cycle then starts at phase 0 of the reference.
        ref = np.sin(2 * math.pi * self.t / PERIOD)
        b = phase.boundaries_from_crossings(self.t, ref)
        avg = phase.phase_average(self.t, self.y, b, bins=40)
        self.assertGreaterEqual(avg.n_cycles, 38)
        self.assertAlmostEqual(avg.mean_period, PERIOD, places=6)
        np.testing.assert_allclose(avg.mean, cycle(avg.phase), atol=0.032)

    def test_noisy_crossing_signal_does_not_split_cycles(self):
        # Reference with 10 % noise, coarsely sampled: the Schmitt band keeps one
        # crossing per cycle: crossings at T, 2T, ..., 39T (t = 0 has no trough before it),
        # so 38 cycles, each of about the true period.
        rng = np.random.default_rng(3)
        t = np.arange(0, 40 * PERIOD, 0.02)
        ref = np.sin(2 * math.pi * t / PERIOD) + rng.normal(0, 0.1, t.size)
        b = phase.boundaries_from_crossings(t, ref)
        self.assertEqual(b.size - 1, 38)
        # crossing-time jitter ~ noise / slope = 0.1 / (2 pi / T) = 0.025 s per crossing
        np.testing.assert_allclose(np.diff(b), PERIOD, atol=0.12)
        self.assertAlmostEqual(np.mean(np.diff(b)), PERIOD, delta=0.005)

    def test_cycle_statistics_of_a_known_cycle(self):
        # y = 0.3 + sin + 0.4 cos(2.) sampled finely: per cycle the extremes of cycle(),
        # its mean 0.3 and its rms sqrt(0.3^2 + 1/2 + 0.4^2/2), independent of the noise-free
        # cycle's start.
        t = np.arange(0, 10 * PERIOD + 1e-9, 0.001)
        y = cycle(t / PERIOD)
        b = phase.boundaries_from_period(t, PERIOD)
        c = phase.cycle_statistics(t, y, b)
        self.assertEqual(c.start.size, 10)
        fine = cycle(np.linspace(0, 1, 200001))
        np.testing.assert_allclose(c.max, fine.max(), atol=1e-5)
        np.testing.assert_allclose(c.min, fine.min(), atol=1e-5)
        np.testing.assert_allclose(c.range, fine.max() - fine.min(), atol=2e-5)
        np.testing.assert_allclose(c.mean, 0.3, atol=1e-6)
        np.testing.assert_allclose(c.rms, math.sqrt(0.09 + 0.5 + 0.08), atol=1e-6)

    def test_no_cycle(self):
        t = np.linspace(0, 1, 50)
        with self.assertRaises(PostError):
            phase.boundaries_from_crossings(t, t)
        with self.assertRaises(PostError):
            phase.boundaries_from_period(t, 2.0)


if __name__ == "__main__":
    unittest.main()
