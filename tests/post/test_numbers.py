"""Dimensionless numbers of the reference stem (kelp_post.numbers)."""

import math
import tempfile
import unittest
from pathlib import Path

import numpy as np

import synthetic
from kelp_post import numbers
from kelp_post.io import PostError


class NumbersTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.case = Path(self.tmp.name) / "case.xml"
        self.case.write_text(synthetic.CASE_XML)

    def tearDown(self):
        self.tmp.cleanup()

    def test_reference_stem_by_hand(self):
        # Reference stem: l = 0.25 m, d = b = 0.01 m, E = 0.82e6 Pa, rho_s = 290 kg/m^3,
        # in water rho = 1000 kg/m^3, nu = 1e-6 m^2/s, g = 9.81 m/s^2, U_w = 0.1 m/s, T = 2 s.
        #   I   = pi d^4/64   = pi * 1e-8 / 64      = 4.908739e-10 m^4
        #   EI  = 0.82e6 * I                          = 4.025166e-4 N m^2
        #   A   = pi d^2/4    = 7.853982e-5 m^2
        #   l^3 = 0.015625 m^3
        #   Ca  = 1000 * 0.01 * 0.1^2 * 0.015625 / 4.025166e-4  = 1.5625e-3 / 4.025166e-4
        #       (closed form 64 rho U^2 l^3 / (pi E d^3) = 10 / (0.82 pi)) = 3.881826
        #   B   = (1000 - 290) * 9.81 * 7.853982e-5 * 0.015625 / 4.025166e-4
        #       (closed form A/I = 16/d^2: 16 (rho - rho_s) g l^3 / (E d^2)
        #        = 6965.1 * 0.25 / 82 = 1741.275 / 82) = 21.235061
        #   A_w = 0.1 * 2 / (2 pi) = 0.0318310 m;  L = 0.25 / 0.0318310 = 7.853982
        #   KC  = 0.1 * 2 / 0.01 = 20;  Re = 0.1 * 0.01 / 1e-6 = 1000
        case = numbers.read_case(self.case)
        self.assertAlmostEqual(case.gravity, 9.81)
        stem = numbers.pick_stem(case)
        r = numbers.dimensionless(stem, 0.1, 2.0, 1000.0, 1.0e-6, case.gravity)
        got = {k: v for k, v, _ in r["numbers"] + r["derived"]}
        self.assertAlmostEqual(got["EI"] / 4.025166e-4, 1.0, places=6)
        self.assertAlmostEqual(got["Ca"], 3.881826, places=5)
        self.assertAlmostEqual(got["B"], 21.235061, places=5)
        self.assertAlmostEqual(got["L"], 7.853982, places=5)
        self.assertAlmostEqual(got["KC"], 20.0, places=9)
        self.assertAlmostEqual(got["Re"], 1000.0, places=6)
        self.assertIn("| Ca |", numbers.numbers_table(r))

    def test_velocity_from_gauge(self):
        # u = 0.1 sin(2 pi t / 2) + 0.02: half the peak-to-peak is 0.1, period 2 s.
        t = np.arange(0, 20.0, 0.001)
        u = 0.1 * np.sin(math.pi * t) + 0.02
        u_w, period, n = numbers.velocity_from_gauge(t, u)
        self.assertAlmostEqual(u_w, 0.1, places=6)
        self.assertAlmostEqual(period, 2.0, places=6)
        self.assertEqual(n, 8)  # crossings at 2, 4, ..., 18 s (t = 0 is not preceded by a trough)

    def test_submerged_length(self):
        stem = numbers.pick_stem(numbers.read_case(self.case))
        self.assertAlmostEqual(numbers.submerged_length(stem, 0.2), 0.2)
        self.assertAlmostEqual(numbers.submerged_length(stem, 0.5), 0.25)
        with self.assertRaises(PostError):
            numbers.submerged_length(stem, None)

    def test_bad_case(self):
        bad = Path(self.tmp.name) / "bad.xml"
        bad.write_text("<kelp><stem name='s' length='x'/></kelp>")
        with self.assertRaises(PostError):
            numbers.read_case(bad)
        with self.assertRaises(PostError):
            numbers.pick_stem(numbers.read_case(self.case), "nope")


if __name__ == "__main__":
    unittest.main()
