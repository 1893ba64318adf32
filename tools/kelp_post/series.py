"""Tip displacement and total horizontal force time series of one stem."""

from .io import PostError

PANELS = [  # (key, label, unit, reference-column candidates)
    ("dx", "tip displacement x", "m", ("dx_m", "tip_dx_m")),
    ("dz", "tip displacement z", "m", ("dz_m", "tip_dz_m")),
    ("fx", "total horizontal force", "N", ("fx_N", "force_x_N")),
]


def stem_series(stem):
    """time, and dx, dz (tip relative to the first frame) [m], fx (sum of force x) [N]."""
    tip = stem.nodes[:, -1, :]
    return stem.time, {"dx": tip[:, 0] - tip[0, 0], "dz": tip[:, 2] - tip[0, 2],
                       "fx": stem.force[:, :, 0].sum(axis=1)}


def reference_series(table):
    """The panels a reference table provides: {key: (time, values)}; at least one."""
    out = {}
    for key, _, _, names in PANELS:
        for n in names:
            if table.has(n):
                out[key] = (table.time, table.get(n))
                break
    if not out:
        wanted = ", ".join(ns[0] for *_, ns in PANELS)
        raise PostError(f"{table.source}: no reference column; expected time_s and any of "
                        f"{wanted}")
    return out
