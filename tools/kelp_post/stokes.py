"""Second-order Stokes waves (the target of the flume, docs/WAVES.md) for the overlays of
phase-averaged runs: free-surface elevation eta and horizontal velocity u at a height above
the bed, over one period with the crest at phase 0, and the phase of a record's first
harmonic (to put each run's crest at phase 0 too)."""

import math

import numpy as np

from .io import PostError

G = 9.81


def wavenumber(period, depth, g=G):
    """k of the linear dispersion relation omega^2 = g k tanh(k h) (Newton)."""
    if not (period > 0 and depth > 0):
        raise PostError(f"the wave needs a period and a depth > 0, got T = {period}, h = {depth}")
    w = 2 * math.pi / period
    k = w * w / g / math.sqrt(math.tanh(w * w * depth / g))  # Fenton's explicit start
    for _ in range(50):
        f = g * k * math.tanh(k * depth) - w * w
        df = g * math.tanh(k * depth) + g * k * depth / math.cosh(k * depth) ** 2
        step = f / df
        k -= step
        if abs(step) < 1e-14 * k:
            break
    return k


def eta(phase, height, period, depth):
    """eta(theta) [m], theta = 2 pi phase, crest at phase 0 (second order)."""
    k = wavenumber(period, depth)
    kh = k * depth
    th = 2 * math.pi * np.asarray(phase, dtype=float)
    a2 = (k * height * height / 16) * math.cosh(kh) * (2 + math.cosh(2 * kh)) / math.sinh(kh) ** 3
    return 0.5 * height * np.cos(th) + a2 * np.cos(2 * th)


def velocity(phase, height, period, depth, z):
    """u(theta) [m/s] at height z above the bed, crest at phase 0 (second order)."""
    if not 0 <= z <= depth:
        raise PostError(f"the velocity height must lie in [0, h] = [0, {depth:g}] m, got {z:g}")
    k = wavenumber(period, depth)
    w = 2 * math.pi / period
    kh = k * depth
    th = 2 * math.pi * np.asarray(phase, dtype=float)
    u1 = 0.5 * height * w * math.cosh(k * z) / math.sinh(kh)
    u2 = (3.0 / 16) * height * height * w * k * math.cosh(2 * k * z) / math.sinh(kh) ** 4
    return u1 * np.cos(th) + u2 * np.cos(2 * th)


def crest_phase(phase, values):
    """The phase in [0, 1) of the first harmonic's crest of a phase-averaged record."""
    th = 2 * math.pi * np.asarray(phase, dtype=float)
    c = np.sum(values * np.exp(-1j * th))
    return (-math.atan2(c.imag, c.real) / (2 * math.pi)) % 1.0
