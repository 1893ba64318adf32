"""Spectrum: amplitude-correct single-sided FFT (kelp_post.spectrum)."""

import math
import unittest

import numpy as np

import synthetic  # noqa: F401  (puts tools/ on sys.path)
from kelp_post import spectrum
from kelp_post.io import PostError


class SpectrumTest(unittest.TestCase):
    def test_sine_amplitude_and_frequency_whole_periods(self):
        # A = 0.037 m at f = 1.3 Hz with a mean offset, sampled at 200 Hz over 10.4 s and
        # trimmed to whole periods T = 1/f: the peak is exactly on a bin.
        f, amp = 1.3, 0.037
        t = np.arange(0, 10.4, 0.005)
        y = 0.2 + amp * np.sin(2 * math.pi * f * t + 0.4)
        spec = spectrum.amplitude_spectrum(t, y, period=1 / f)
        (fp, ap), = spectrum.find_peaks(spec, 1)
        self.assertLessEqual(abs(fp - f), spec.df)
        self.assertAlmostEqual(ap / amp, 1.0, delta=0.01)
        self.assertEqual(spec.periods, 13)
        self.assertAlmostEqual(spec.mean, 0.2, places=6)

    def test_two_tones(self):
        # 0.5 sin(2 pi 0.5 t) + 0.1 sin(2 pi 2.5 t), T = 2 s (both are harmonics of 1/T).
        t = np.arange(0, 20.0, 0.01)
        y = 0.5 * np.sin(2 * math.pi * 0.5 * t) + 0.1 * np.sin(2 * math.pi * 2.5 * t)
        spec = spectrum.amplitude_spectrum(t, y, period=2.0)
        peaks = spectrum.find_peaks(spec, 2)
        self.assertEqual(len(peaks), 2)
        for (fp, ap), (fe, ae) in zip(peaks, [(0.5, 0.5), (2.5, 0.1)]):
            self.assertLessEqual(abs(fp - fe), spec.df)
            self.assertAlmostEqual(ap / ae, 1.0, delta=0.01)

    def test_hann_window_coherent_sine(self):
        # Windowed (no trimming): on a bin frequency the Hann window is amplitude-correct
        # too (coherent gain sum(w)); off-bin it loses at most ~15 % (scalloping).
        t = np.arange(0, 10.0, 0.01)
        y = 2.0 * np.sin(2 * math.pi * 3.0 * t)
        spec = spectrum.amplitude_spectrum(t, y, window="hann")
        (fp, ap), = spectrum.find_peaks(spec, 1)
        self.assertLessEqual(abs(fp - 3.0), spec.df)
        self.assertAlmostEqual(ap / 2.0, 1.0, delta=0.01)
        y = 2.0 * np.sin(2 * math.pi * 3.05 * t)
        spec = spectrum.amplitude_spectrum(t, y, window="hann")
        (fp, ap), = spectrum.find_peaks(spec, 1)
        self.assertLessEqual(abs(fp - 3.05), spec.df)
        self.assertGreater(ap / 2.0, 0.84)

    def test_uneven_sampling_is_resampled(self):
        t = np.sort(np.random.default_rng(1).uniform(0, 8, 3000))
        y = np.sin(2 * math.pi * 1.0 * t)
        spec = spectrum.amplitude_spectrum(t, y, period=1.0)
        self.assertTrue(spec.resampled)
        (fp, ap), = spectrum.find_peaks(spec, 1)
        self.assertLessEqual(abs(fp - 1.0), spec.df)
        self.assertAlmostEqual(ap, 1.0, delta=0.01)

    def test_record_shorter_than_period(self):
        t = np.arange(0, 1.0, 0.01)
        with self.assertRaises(PostError):
            spectrum.amplitude_spectrum(t, np.sin(t), period=5.0)


if __name__ == "__main__":
    unittest.main()
