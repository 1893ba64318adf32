"""The speed-accuracy trade of a `kelp sweep`: its sweep.csv read, the Pareto front of error
against time, and the observed convergence order along the resolution keys."""

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import convergence
from .io import PostError

# Error columns tried, in order, when --error is not given.
ERROR_COLUMNS = ("tip_error_rel", "period_error_rel")
# Varied keys that are resolutions (the error should fall as a power of them).
RESOLUTION_SUFFIXES = ("segments", "dp")


@dataclass
class Sweep:
    path: str
    keys: list  # the varied keys (the columns before exit_code)
    rows: list  # dicts of column -> text
    columns: list = field(default_factory=list)

    def numbers(self, column, rows=None):
        return np.array([_number(r.get(column, "")) for r in (rows or self.rows)])


def _number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def read_sweep(path):
    """Read DIR/sweep.csv (or the CSV given)."""
    p = Path(path)
    if p.is_dir():
        p = p / "sweep.csv"
    if not p.exists():
        raise PostError(f"no such file: {p} (is it a kelp sweep directory?)")
    with open(p, newline="") as f:
        reader = csv.DictReader(f)
        columns = reader.fieldnames or []
        rows = [r for r in reader if None not in r.values()]
    if "exit_code" not in columns:
        raise PostError(f"{p}: no exit_code column: not a kelp sweep table")
    if not rows:
        raise PostError(f"{p}: no runs in the table yet")
    keys = columns[:columns.index("exit_code")]
    return Sweep(str(p), keys, rows, columns)


def short_key(key):
    """stem.segments -> segments, solver.rtol -> rtol."""
    return key.rsplit(".", 1)[-1]


def label(row, keys):
    return ", ".join(f"{short_key(k)}={row[k]}" for k in keys)


def pick_error(sweep, error=None):
    if error:
        if error not in sweep.columns:
            raise PostError(f"{sweep.path}: no column '{error}' "
                            f"(columns: {', '.join(sweep.columns)})")
        return error
    for c in ERROR_COLUMNS:
        if c in sweep.columns and np.isfinite(sweep.numbers(c)).any():
            return c
    for c in sweep.columns:
        if c.startswith("rmse_") and np.isfinite(sweep.numbers(c)).any():
            return c
    raise PostError(f"{sweep.path}: no error column (tip_error_rel, period_error_rel, rmse_*): "
                    "give one with --error")


@dataclass
class Trade:
    error: str
    time: str
    labels: list  # per drawn run: "segments=20, rtol=1e-6"
    marks: list  # per drawn run, on the figure: "20, 1e-6" (the keys in `keys`)
    keys: list
    t: np.ndarray
    e: np.ndarray
    front: np.ndarray  # indices into t/e of the Pareto front, fastest first
    left_out: list  # (label, why) of the runs not drawn
    rows: list  # the drawn rows


def pareto_front(t, e):
    """Indices of the runs no other run beats in both time and error, by increasing time."""
    order = sorted(range(len(t)), key=lambda i: (t[i], e[i]))
    front, best = [], math.inf
    for i in order:
        if e[i] < best * (1 - 1e-9):  # an equal error (to round-off) is no gain
            front.append(i)
            best = e[i]
    return np.array(front, dtype=int)


def trade(sweep, error=None, time="wall_s"):
    if time not in sweep.columns:
        raise PostError(f"{sweep.path}: no column '{time}'")
    error = pick_error(sweep, error)
    labels, t, e, left, rows = [], [], [], [], []
    for r in sweep.rows:
        lab = label(r, sweep.keys)
        ti, ei = _number(r[time]), _number(r[error])
        if r["exit_code"] != "0":
            left.append((lab, f"exit code {r['exit_code']}"))
        elif not (ei > 0 and math.isfinite(ei)):
            left.append((lab, f"{error} = {r[error]} (not drawn on log axes"
                              f"{': the reference run' if ei == 0 else ''})"))
        elif not ti > 0:
            left.append((lab, f"{time} = {r[time]}"))
        else:
            labels.append(lab)
            t.append(ti)
            e.append(ei)
            rows.append(r)
    if not t:
        raise PostError(f"{sweep.path}: no completed run with a positive {error} to draw")
    t, e = np.array(t), np.array(e)
    marks = [", ".join(r[k] for k in sweep.keys) for r in rows]
    return Trade(error, time, labels, marks, [short_key(k) for k in sweep.keys], t, e,
                 pareto_front(t, e), left, rows)


@dataclass
class Convergence:
    key: str  # the resolution key
    groups: list  # (label of the other keys' values, Fit or None, x, e)


def convergence_along(sweep, tr):
    """Per resolution key, the error against its values for each combination of the other
    keys, with the fitted order where two or more distinct values are positive."""
    out = []
    for key in sweep.keys:
        if not short_key(key).endswith(RESOLUTION_SUFFIXES):
            continue
        x = sweep.numbers(key, tr.rows)
        if not np.isfinite(x).all():
            continue
        others = [k for k in sweep.keys if k != key]
        groups = {}
        for i, r in enumerate(tr.rows):
            groups.setdefault(label(r, others), []).append(i)
        res = []
        for name, idx in groups.items():
            xi, ei = x[idx], tr.e[idx]
            try:
                fit = convergence.fit_order(xi, ei) if np.unique(xi).size >= 2 else None
            except PostError:
                fit = None
            order = np.argsort(xi)
            res.append((name, fit, xi[order], ei[order]))
        out.append(Convergence(key, res))
    return out


def front_text(tr):
    lines = [f"Pareto front ({tr.error} against {tr.time}), fastest first:"]
    for i in tr.front:
        lines.append(f"  {tr.labels[i]}: {tr.time} = {tr.t[i]:.4g}, {tr.error} = {tr.e[i]:.4g}")
    for lab, why in tr.left_out:
        lines.append(f"  not drawn: {lab}: {why}")
    return "\n".join(lines)
