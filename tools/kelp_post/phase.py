"""Phase averaging over cycles.

Cycles are either [t0 + kT, t0 + (k+1)T] for a given period T, or the intervals between
successive zero up-crossings (of the signal minus its mean, linearly interpolated, with a
Schmitt-trigger band of +-0.5 std against noise) of a chosen reference signal. Each cycle is interpolated onto the phase grid
phi_j = (j + 1/2)/bins, j = 0..bins-1 (phase measured in periods, t = t_k + phi (t_{k+1} - t_k)),
and mean, standard deviation, minimum and maximum are taken over cycles at each phi_j.
"""

from dataclasses import dataclass

import numpy as np

from .io import PostError
from .signal import check_series, up_crossings


@dataclass
class PhaseAverage:
    phase: np.ndarray   # phi in [0, 1) [-], bin centres
    cycles: np.ndarray  # (n_cycles, bins) the signal in each cycle
    starts: np.ndarray  # cycle boundary times (n_cycles + 1) [s]

    @property
    def mean(self):
        return self.cycles.mean(axis=0)

    @property
    def std(self):
        return self.cycles.std(axis=0)

    @property
    def min(self):
        return self.cycles.min(axis=0)

    @property
    def max(self):
        return self.cycles.max(axis=0)

    @property
    def n_cycles(self):
        return self.cycles.shape[0]

    @property
    def mean_period(self):
        return float(np.mean(np.diff(self.starts)))


def boundaries_from_period(t, period, t0=None):
    """Cycle boundaries t0 + kT that lie inside the record."""
    if period <= 0:
        raise PostError(f"--period must be positive, got {period}")
    start = t[0] if t0 is None else t0
    n = int(np.floor((t[-1] - start) / period + 1e-9))
    if start < t[0] or n < 1:
        raise PostError(f"record [{t[0]:g}, {t[-1]:g}] s holds no whole period of {period:g} s "
                        f"from t0 = {start:g} s")
    return start + period * np.arange(n + 1)


def boundaries_from_crossings(t, y, t0=None, hysteresis=0.5):
    """Cycle boundaries at the zero up-crossings of y - mean(y) (after t0), with a
    Schmitt-trigger band of hysteresis * std(y) (see signal.up_crossings)."""
    c = up_crossings(t, y, hysteresis=hysteresis)
    if t0 is not None:
        c = c[c >= t0]
    if c.size < 2:
        raise PostError(f"fewer than two up-crossings in the crossing signal "
                        f"({c.size} found): no whole cycle")
    return c


def phase_average(t, y, boundaries, bins=50):
    """Interpolate y onto the phase grid of every cycle between boundaries."""
    t, y = check_series(t, y, "phase")
    if bins < 2:
        raise PostError(f"--bins must be at least 2, got {bins}")
    b = np.asarray(boundaries, dtype=float)
    b = b[(b >= t[0] - 1e-12) & (b <= t[-1] + 1e-12)]
    if b.size < 2:
        raise PostError("no whole cycle inside the signal's time range")
    phi = (np.arange(bins) + 0.5) / bins
    cycles = np.array([np.interp(b[k] + phi * (b[k + 1] - b[k]), t, y)
                       for k in range(b.size - 1)])
    return PhaseAverage(phi, cycles, b)


@dataclass
class CycleStatistics:
    start: np.ndarray  # [s] each cycle's start
    end: np.ndarray    # [s]
    max: np.ndarray    # over the samples inside [start, end]
    min: np.ndarray
    mean: np.ndarray   # time average (trapezoids)
    rms: np.ndarray    # root of the time average of the square

    @property
    def range(self):
        return self.max - self.min


def cycle_statistics(t, y, boundaries):
    """Per cycle [b_k, b_k+1]: extremes of the samples inside it and the time-averaged
    mean and rms (trapezoids over those samples)."""
    t, y = check_series(t, y)
    stats = {k: [] for k in ("start", "end", "max", "min", "mean", "rms")}
    for a, b in zip(boundaries[:-1], boundaries[1:]):
        m = (t >= a - 1e-12) & (t <= b + 1e-12)
        if m.sum() < 2:
            raise PostError(f"cycle [{a:g}, {b:g}] s holds fewer than two samples")
        tc, yc = t[m], y[m]
        span = tc[-1] - tc[0]
        stats["start"].append(a)
        stats["end"].append(b)
        stats["max"].append(yc.max())
        stats["min"].append(yc.min())
        stats["mean"].append(np.trapz(yc, tc) / span)
        stats["rms"].append(np.sqrt(np.trapz(yc * yc, tc) / span))
    return CycleStatistics(**{k: np.asarray(v) for k, v in stats.items()})
