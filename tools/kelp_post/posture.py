"""Stem postures: which frames to draw and their in-plane coordinates."""

import numpy as np

from .io import PostError

PLANES = {"xz": (0, 2), "yz": (1, 2), "xy": (0, 1)}


def plane_axes(plane):
    if plane not in PLANES:
        raise PostError(f"--plane must be one of {', '.join(PLANES)}, got '{plane}'")
    return PLANES[plane]


def window(time, t0=None, t1=None, period=None):
    """[t0, t1] of the instants to draw: explicit, the last period, or the whole record."""
    if period is not None:
        if period <= 0:
            raise PostError(f"--period must be positive, got {period}")
        end = time[-1] if t1 is None else t1
        return max(time[0], end - period), end
    a = time[0] if t0 is None else t0
    b = time[-1] if t1 is None else t1
    if b < a:
        raise PostError(f"--t1 ({b:g}) is before --t0 ({a:g})")
    if b < time[0] or a > time[-1]:
        raise PostError(f"window [{a:g}, {b:g}] s lies outside the record "
                        f"[{time[0]:g}, {time[-1]:g}] s")
    return a, b


def frames(time, t0, t1, count):
    """Indices of up to count frames nearest to evenly spaced instants in [t0, t1]."""
    if count < 1:
        raise PostError(f"--count must be at least 1, got {count}")
    want = np.linspace(t0, t1, count) if count > 1 else np.array([t1])
    idx = np.clip(np.searchsorted(time, want), 1, time.size - 1) if time.size > 1 else \
        np.zeros(want.size, dtype=int)
    if time.size > 1:
        left = idx - 1
        idx = np.where(np.abs(time[left] - want) <= np.abs(time[idx] - want), left, idx)
    return np.unique(idx)


def fade(n, lo=0.15):
    """Alpha per instant, oldest faintest, newest opaque."""
    return np.linspace(lo, 1.0, n) if n > 1 else np.ones(1)


def centrelines(nodes, indices, plane="xz"):
    """(len(indices), N+1, 2) in-plane coordinates of the chosen frames."""
    i, j = plane_axes(plane)
    return nodes[indices][:, :, [i, j]]
