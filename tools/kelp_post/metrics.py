"""Error metrics between a run series and a reference after time alignment.

Alignment shifts the reference in time by s: the reference value at its time t_r is
compared with the run at t_r + s.  Modes: ``none`` (s = 0), ``shift=S`` (s = S seconds)
and ``xcorr`` (s at the peak of the cross-correlation of the two de-meaned series, both
linearly interpolated onto a common uniform grid at the finer of the two median steps,
refined to a sub-sample shift by least squares; see :func:`xcorr_shift`).
The shifted reference is then linearly interpolated onto the run's own sample times
inside the overlap of the two records, and on those common samples

    RMSE = sqrt(mean((y - y_ref)^2)),  MAE = mean(|y - y_ref|),
    max, min and peak-to-peak (max - min) of each series.
"""

import math
from dataclasses import dataclass

import numpy as np

from .io import PostError
from .signal import check_series


@dataclass
class Comparison:
    shift: float        # reference shift s [s]
    time: np.ndarray    # common times [s]
    run: np.ndarray
    ref: np.ndarray

    def metrics(self):
        """Ordered (name, value) pairs."""
        e = self.run - self.ref
        return [
            ("shift_s", self.shift),
            ("samples", int(self.time.size)),
            ("rmse", float(np.sqrt(np.mean(e * e)))),
            ("mae", float(np.mean(np.abs(e)))),
            ("run_max", float(self.run.max())),
            ("run_min", float(self.run.min())),
            ("run_p2p", float(np.ptp(self.run))),
            ("ref_max", float(self.ref.max())),
            ("ref_min", float(self.ref.min())),
            ("ref_p2p", float(np.ptp(self.ref))),
        ]


def parse_align(text):
    """'none' | 'xcorr' | 'shift=SECONDS' -> (mode, seconds)."""
    if text in ("none", "xcorr"):
        return text, 0.0
    if text.startswith("shift="):
        try:
            return "shift", float(text[len("shift="):])
        except ValueError:
            pass
    raise PostError(f"--align must be none, xcorr or shift=SECONDS, got '{text}'")


def _misfit(t, y, tr, yr, shift):
    """Mean squared difference of the de-meaned series, reference shifted by shift."""
    ts = tr + shift
    keep = (t >= ts[0]) & (t <= ts[-1])
    if np.count_nonzero(keep) < 2:
        return np.inf
    e = (y[keep] - y.mean()) - (np.interp(t[keep], ts, yr) - yr.mean())
    return float(np.mean(e * e))


def xcorr_shift(t, y, tr, yr, max_shift=None):
    """Shift s of the reference: the cross-correlation peak, refined to a sub-sample shift.

    Both de-meaned series are interpolated onto a common uniform grid (the finer median
    step dt) and cross-correlated; the (overlap-weighted) maximum picks the lag, which
    favours small shifts and so the right cycle of a periodic signal. Because that
    weighting biases the peak by a few samples, the lag is then refined by minimising the
    mean squared difference of the de-meaned series over integer lags within
    +-max(20 dt, 2 % of the record) of the peak, and finally by a golden-section search
    within +-1 dt. For a periodic signal the peaks one period apart are nearly equal:
    max_shift [s] restricts the search to |s| <= max_shift (less than half a period
    makes the choice unique).
    """
    dt = float(min(np.median(np.diff(t)), np.median(np.diff(tr))))
    lo, hi = min(t[0], tr[0]), max(t[-1], tr[-1])
    grid = lo + dt * np.arange(int(np.floor((hi - lo) / dt)) + 1)
    ma = (grid >= t[0]) & (grid <= t[-1])
    mb = (grid >= tr[0]) & (grid <= tr[-1])
    a = np.where(ma, np.interp(grid, t, y - y.mean()), 0.0)
    b = np.where(mb, np.interp(grid, tr, yr - yr.mean()), 0.0)
    n = grid.size
    nfft = 1 << int(np.ceil(np.log2(2 * n - 1)))
    r = np.fft.irfft(np.fft.rfft(a, nfft) * np.conj(np.fft.rfft(b, nfft)), nfft)
    raw = np.concatenate((r[nfft - (n - 1):], r[:n]))  # raw[k] = sum_n a[n + lag_k] b[n]
    lags = (np.arange(raw.size) - (n - 1)) * dt
    if max_shift is not None:
        raw = np.where(np.abs(lags) <= max_shift + 0.5 * dt, raw, -np.inf)
    lag0 = float(lags[int(np.argmax(raw))])
    reach = max(20, int(0.02 * grid.size))
    cand = lag0 + dt * np.arange(-reach, reach + 1)
    if max_shift is not None:
        cand = cand[np.abs(cand) <= max_shift + 0.5 * dt]
    cost = np.array([_misfit(t, y, tr, yr, c) for c in cand])
    if not np.any(np.isfinite(cost)):
        raise PostError("xcorr: the series do not overlap near the correlation peak")
    best = float(cand[int(np.argmin(cost))])
    lo_s, hi_s = best - dt, best + dt
    if max_shift is not None:
        lo_s, hi_s = max(lo_s, -max_shift), min(hi_s, max_shift)
    g = (math.sqrt(5) - 1) / 2
    x1, x2 = hi_s - g * (hi_s - lo_s), lo_s + g * (hi_s - lo_s)
    f1, f2 = _misfit(t, y, tr, yr, x1), _misfit(t, y, tr, yr, x2)
    for _ in range(40):
        if f1 <= f2:
            hi_s, x2, f2 = x2, x1, f1
            x1 = hi_s - g * (hi_s - lo_s)
            f1 = _misfit(t, y, tr, yr, x1)
        else:
            lo_s, x1, f1 = x1, x2, f2
            x2 = lo_s + g * (hi_s - lo_s)
            f2 = _misfit(t, y, tr, yr, x2)
    return 0.5 * (lo_s + hi_s)


def compare(t, y, tr, yr, align="none", max_shift=None):
    """Align the reference, interpolate it onto the run's times in the overlap."""
    t, y = check_series(t, y, "run series")
    tr, yr = check_series(tr, yr, "reference series")
    mode, shift = parse_align(align) if isinstance(align, str) else align
    if mode == "xcorr":
        shift = xcorr_shift(t, y, tr, yr, max_shift)
    ts = tr + shift
    keep = (t >= ts[0] - 1e-12) & (t <= ts[-1] + 1e-12)
    if np.count_nonzero(keep) < 2:
        raise PostError(f"run [{t[0]:g}, {t[-1]:g}] s and reference "
                        f"[{ts[0]:g}, {ts[-1]:g}] s (shift {shift:g} s) do not overlap")
    tc = t[keep]
    return Comparison(shift, tc, y[keep], np.interp(tc, ts, yr))


def metrics_markdown(pairs, run_label, ref_label):
    lines = [f"Comparison of `{run_label}` with reference `{ref_label}`", "",
             "| metric | value |", "|---|---|"]
    lines += [f"| {k} | {_fmt(v)} |" for k, v in pairs]
    return "\n".join(lines) + "\n"


def _fmt(v):
    return str(v) if isinstance(v, int) else f"{v:.6g}"
