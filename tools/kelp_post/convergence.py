"""Observed order of convergence: least-squares fit of log(e) = log(C) - p log(x)."""

from dataclasses import dataclass

import numpy as np

from .io import PostError


@dataclass
class Fit:
    order: float  # p in e = C x^-p (positive when e falls as x grows)
    constant: float
    x: np.ndarray
    y: np.ndarray

    def predict(self, x):
        return self.constant * np.asarray(x, dtype=float) ** (-self.order)


def fit_order(x, y, last=None):
    """Fit e = C x^-p to the positive (x, |e|) pairs; with last=K only the last K rows
    (in the given order: list the finest resolution last)."""
    x = np.asarray(x, dtype=float)
    y = np.abs(np.asarray(y, dtype=float))
    if last is not None:
        if last < 2:
            raise PostError(f"--last must be at least 2, got {last}")
        x, y = x[-last:], y[-last:]
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    x, y = x[ok], y[ok]
    order = np.argsort(x)
    x, y = x[order], y[order]
    if x.size < 2 or np.unique(x).size < 2:
        raise PostError(f"convergence fit needs at least two distinct positive points, "
                        f"has {x.size}")
    slope, intercept = np.polyfit(np.log(x), np.log(y), 1)
    return Fit(float(-slope), float(np.exp(intercept)), x, y)
