"""Small signal utilities shared by spectrum, phase and metrics."""

import numpy as np

from .io import PostError


def check_series(t, y, what="series", min_len=2):
    """Validate a (time, values) pair: same length, finite, strictly increasing time."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.ndim != 1 or y.shape != t.shape:
        raise PostError(f"{what}: time and values differ in shape ({t.shape} vs {y.shape})")
    if t.size < min_len:
        raise PostError(f"{what}: needs at least {min_len} samples, has {t.size}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        raise PostError(f"{what}: contains NaN or infinite values")
    if np.any(np.diff(t) <= 0):
        raise PostError(f"{what}: time_s is not strictly increasing")
    return t, y


def uniform(t, y, rtol=1e-6):
    """(t, y, dt) on a uniform grid: as given when the steps agree within rtol, else
    linearly interpolated onto the median step (and flagged as resampled)."""
    dts = np.diff(t)
    dt = float(np.median(dts))
    if np.max(np.abs(dts - dt)) <= rtol * dt:
        return t, y, dt, False
    n = int(np.floor((t[-1] - t[0]) / dt + 1e-9)) + 1
    tu = t[0] + dt * np.arange(n)
    return tu, np.interp(tu, t, y), dt, True


def up_crossings(t, y, level=None, hysteresis=0.5):
    """Times of upward crossings of level (default: the mean), linearly interpolated.

    Schmitt trigger with band h = hysteresis * std(y): a crossing counts when the signal
    rises from below level - h to above level + h, and is placed at the last sign change
    of (y - level) before it rose above level + h, so noise near the level does not split
    a cycle. hysteresis=0 counts every upward sign change.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    lev = float(np.mean(y)) if level is None else float(level)
    s = y - lev
    cand = np.nonzero((s[:-1] < 0) & (s[1:] >= 0))[0]
    h = hysteresis * float(np.std(y))
    if h > 0:
        state = np.where(s > h, 1, np.where(s < -h, -1, 0))
        k = np.nonzero(state)[0]
        st = state[k]
        rise = k[1:][(st[:-1] == -1) & (st[1:] == 1)]  # first sample above +h after a low
        j = np.searchsorted(cand, rise, side="left") - 1  # last sign change before it
        cand = np.unique(cand[j[j >= 0]])
    i = cand
    frac = -s[i] / (s[i + 1] - s[i])
    return t[i] + frac * (t[i + 1] - t[i])
