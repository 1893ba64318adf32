"""Single-sided, amplitude-correct spectra (numpy.fft).

Normalisation: for M samples with window w (all ones when not windowed),
A_k = 2 |X_k| / sum(w) for 0 < f_k < f_Nyquist and A_k = |X_k| / sum(w) at f = 0 and at
the Nyquist bin, so a sine of amplitude A at a bin frequency shows a peak of height A.
With --period T the record is trimmed to the last whole number of periods (then a
component at a harmonic of 1/T falls exactly on a bin, no leakage).
"""

from dataclasses import dataclass

import numpy as np

from .io import PostError
from .signal import check_series, uniform

WINDOWS = {"none": np.ones, "hann": np.hanning, "hamming": np.hamming,
           "blackman": np.blackman}


@dataclass
class Spectrum:
    freq: np.ndarray       # [Hz]
    amplitude: np.ndarray  # same unit as the signal
    df: float              # bin width [Hz]
    duration: float        # analysed record length [s]
    periods: int           # whole periods analysed (0 when not trimmed)
    window: str
    mean: float            # mean removed before the transform
    resampled: bool        # True when the input was interpolated onto a uniform grid


def trim_to_periods(t, y, period):
    """Last whole number of periods of a uniformly sampled record: (t, y, n_periods)."""
    if period <= 0:
        raise PostError(f"--period must be positive, got {period}")
    dt = t[1] - t[0]
    span = t[-1] - t[0] + dt  # each sample stands for dt
    n = int(np.floor(span / period + 1e-9))
    if n < 1:
        raise PostError(f"record ({span:g} s) is shorter than one period ({period:g} s)")
    m = int(round(n * period / dt))
    m = min(m, t.size)
    return t[-m:], y[-m:], n


def amplitude_spectrum(t, y, period=None, window="none", remove_mean=True):
    """Amplitude spectrum of y(t); see the module docstring for the normalisation."""
    t, y = check_series(t, y, "spectrum", min_len=4)
    if window not in WINDOWS:
        raise PostError(f"unknown window '{window}' (choose from {', '.join(WINDOWS)})")
    t, y, dt, resampled = uniform(t, y)
    n_periods = 0
    if period is not None:
        t, y, n_periods = trim_to_periods(t, y, period)
    mean = float(np.mean(y)) if remove_mean else 0.0
    m = y.size
    w = WINDOWS[window](m)
    x = np.fft.rfft((y - mean) * w)
    amp = np.abs(x) / np.sum(w)
    amp[1:] *= 2.0
    if m % 2 == 0:
        amp[-1] /= 2.0  # the Nyquist bin has no mirror image
    freq = np.fft.rfftfreq(m, dt)
    return Spectrum(freq, amp, 1.0 / (m * dt), m * dt, n_periods, window, mean, resampled)


def find_peaks(spec, count=5, rel_threshold=0.01):
    """Up to count local maxima (f > 0) above rel_threshold of the largest, by height."""
    a = spec.amplitude
    if a.size < 3:
        return []
    inner = np.arange(1, a.size - 1)
    is_peak = (a[inner] >= a[inner - 1]) & (a[inner] > a[inner + 1])
    idx = list(inner[is_peak])
    if a.size > 2 and a[-1] > a[-2]:
        idx.append(a.size - 1)
    if not idx:
        return []
    idx = np.array(idx)
    top = a[idx].max()
    idx = idx[a[idx] >= rel_threshold * top]
    idx = idx[np.argsort(-a[idx])][:count]
    return [(float(spec.freq[i]), float(a[i])) for i in idx]


def peaks_text(peaks, unit=""):
    lines = [f"{'rank':>4}  {'f [Hz]':>12}  {'amplitude':>14}"]
    for k, (f, a) in enumerate(peaks, 1):
        lines.append(f"{k:>4}  {f:12.6g}  {a:14.6g}{(' ' + unit) if unit else ''}")
    return "\n".join(lines)
