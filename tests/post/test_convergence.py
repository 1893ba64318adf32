"""Observed order of convergence (kelp_post.convergence)."""

import unittest

import numpy as np

import synthetic  # noqa: F401
from kelp_post import convergence
from kelp_post.io import PostError


class ConvergenceTest(unittest.TestCase):
    def test_second_order(self):
        n = np.array([5, 10, 20, 40, 80, 160])
        fit = convergence.fit_order(n, 3.7 * n ** -2.0)
        self.assertEqual(f"{fit.order:.2f}", "2.00")
        self.assertAlmostEqual(fit.order, 2.0, places=10)
        self.assertAlmostEqual(fit.constant, 3.7, places=8)

    def test_last_points_and_dp(self):
        # dp (spacing) as x: e = C dp^2 grows with dp, order -2 in the e = C x^-p convention.
        dp = np.array([0.04, 0.02, 0.01, 0.005])
        e = 0.5 * dp ** 2
        e[0] *= 3  # a pre-asymptotic coarse point, excluded with last=3
        fit = convergence.fit_order(dp, e, last=3)
        self.assertAlmostEqual(fit.order, -2.0, places=8)

    def test_too_few_points(self):
        with self.assertRaises(PostError):
            convergence.fit_order([10], [0.1])


if __name__ == "__main__":
    unittest.main()
