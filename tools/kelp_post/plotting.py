"""Figures for every subcommand, in one style. Uses matplotlib's object API with the
Agg canvas (no pyplot, no display needed)."""

from pathlib import Path

import matplotlib
import matplotlib.ticker
from matplotlib.figure import Figure

from . import posture as posture_mod

STYLE = {
    "font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "legend.fontsize": 8,
    "xtick.labelsize": 8, "ytick.labelsize": 8, "axes.grid": True, "grid.alpha": 0.3,
    "grid.linewidth": 0.6, "lines.linewidth": 1.2, "legend.frameon": False,
    "axes.spines.top": False, "axes.spines.right": False, "savefig.bbox": "tight",
}
RUN_COLOUR = "C0"
REF_COLOUR = "black"
DPI = 150


def figure(nrows=1, ncols=1, size=(6.0, 3.6), **kw):
    with matplotlib.rc_context(STYLE):
        fig = Figure(figsize=size, layout="constrained")
        axes = fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig, axes


def save(fig, out_dir, basename, pdf=False):
    """Write basename.png (and .pdf) into out_dir; returns the paths written."""
    paths = [Path(out_dir) / f"{basename}.png"]
    if pdf:
        paths.append(Path(out_dir) / f"{basename}.pdf")
    with matplotlib.rc_context(STYLE):
        for p in paths:
            fig.savefig(p, dpi=DPI)
    return paths


def _title(ax, text):
    if text:
        ax.set_title(text, loc="left")


def _tick_text(value, _position):
    """A tick label with three significant digits ("0.0012", "-3.5e-05", "0")."""
    return "0" if value == 0 else f"{value:.3g}"


def _legend_above(ax, title=""):
    """Legend in one row between the title and the axes, clear of the curves."""
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=3, borderaxespad=0.2,
              title=title or None, title_fontsize=9, alignment="left")


def plot_posture(stem, indices, plane="xz", ref_tips=None, title=""):
    i, j = posture_mod.plane_axes(plane)
    xy = posture_mod.centrelines(stem.nodes, indices, plane)
    alphas = posture_mod.fade(len(indices))
    fig, axes = figure(size=(4.8, 5.0))
    ax = axes[0, 0]
    with matplotlib.rc_context(STYLE):
        for line, a in zip(xy, alphas):
            ax.plot(line[:, 0], line[:, 1], color=RUN_COLOUR, alpha=a)
            ax.plot(line[-1, 0], line[-1, 1], "o", color=RUN_COLOUR, alpha=a, ms=4)
        ax.plot(xy[-1, 0, 0], xy[-1, 0, 1], "s", color="0.3", ms=5, label="base")
        ax.plot([], [], "-o", color=RUN_COLOUR, ms=4,
                label=f"kelp, {len(indices)} instants, "
                      f"t = {stem.time[indices[0]]:.3g}-{stem.time[indices[-1]]:.3g} s")
        if ref_tips is not None:
            ax.plot(ref_tips[0], ref_tips[1], "o", mfc="none", mec=REF_COLOUR, ms=6,
                    label="reference tip")
        names = "xyz"
        ax.set_xlabel(f"{names[i]} [m]")
        ax.set_ylabel(f"{names[j]} [m]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=1, borderaxespad=0.2,
                  title=title or None, title_fontsize=9, alignment="left")
    return fig


def plot_series(time, series, panels, reference=None, title=""):
    fig, axes = figure(len(panels), 1, size=(6.0, 1.9 * len(panels) + 0.6), sharex=True)
    with matplotlib.rc_context(STYLE):
        for ax, (key, label, unit, _) in zip(axes[:, 0], panels):
            ax.plot(time, series[key], color=RUN_COLOUR, label="kelp")
            if reference and key in reference:
                tr, yr = reference[key]
                ax.plot(tr, yr, "--", color=REF_COLOUR, lw=1.0, label="reference")
            ax.set_ylabel(f"{label}\n[{unit}]")
            # Tick labels carry their own magnitude: no axis multiplier above the panel,
            # where the legend sits.
            ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(_tick_text))
        axes[-1, 0].set_xlabel("time [s]")
        if reference and panels[0][0] not in reference:  # keep "reference" in the legend
            axes[0, 0].plot([], [], "--", color=REF_COLOUR, lw=1.0, label="reference")
        _legend_above(axes[0, 0], title)
    return fig


def plot_spectrum(spec, peaks, column, unit_label, title=""):
    fig, axes = figure()
    ax = axes[0, 0]
    with matplotlib.rc_context(STYLE):
        ax.plot(spec.freq, spec.amplitude, color=RUN_COLOUR, lw=1.0)
        for f, a in peaks:
            ax.plot(f, a, "v", color="C3", ms=4)
            ax.annotate(f"{f:.4g} Hz", (f, a), textcoords="offset points", xytext=(4, 4),
                        fontsize=7)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"amplitude of {column}{unit_label}")
        how = (f"{spec.periods} periods" if spec.periods else f"{spec.window} window")
        _title(ax, title or f"{column}: single-sided amplitude spectrum "
                            f"({how}, df = {spec.df:.3g} Hz)")
        if peaks:
            ax.set_xlim(0, min(spec.freq[-1], 4 * max(f for f, _ in peaks)))
    return fig


def plot_phase(avg, column, unit_label, spread="std", title=""):
    fig, axes = figure()
    ax = axes[0, 0]
    with matplotlib.rc_context(STYLE):
        if spread == "minmax":
            lo, hi, lab = avg.min, avg.max, "min-max"
        else:
            lo, hi, lab = avg.mean - avg.std, avg.mean + avg.std, "±1 std"
        ax.fill_between(avg.phase, lo, hi, color=RUN_COLOUR, alpha=0.25, lw=0, label=lab)
        ax.plot(avg.phase, avg.mean, color=RUN_COLOUR, label=f"mean of {avg.n_cycles} cycles")
        ax.set_xlim(0, 1)
        ax.set_xlabel("phase t/T [-]")
        ax.set_ylabel(f"{column}{unit_label}")
        ax.legend(loc="best")
        _title(ax, title or f"{column}: phase average (mean T = {avg.mean_period:.4g} s)")
    return fig


def plot_compare(cmp, column, ref_column, unit_label, title=""):
    fig, axes = figure(2, 1, size=(6.0, 4.4), sharex=True)
    a0, a1 = axes[0, 0], axes[1, 0]
    with matplotlib.rc_context(STYLE):
        a0.plot(cmp.time, cmp.run, color=RUN_COLOUR, label=f"kelp: {column}")
        a0.plot(cmp.time, cmp.ref, "--", color=REF_COLOUR, lw=1.0,
                label=f"reference: {ref_column} (shift {cmp.shift:.4g} s)")
        a0.set_ylabel(f"{column}{unit_label}")
        a1.plot(cmp.time, cmp.run - cmp.ref, color="C3")
        a1.set_ylabel(f"run - reference{unit_label}")
        a1.set_xlabel("time [s]")
        _legend_above(a0, title)
    return fig


def plot_convergence(fit, xname, yname, title=""):
    import numpy as np
    fig, axes = figure(size=(4.8, 3.8))
    ax = axes[0, 0]
    with matplotlib.rc_context(STYLE):
        ax.loglog(fit.x, fit.y, "o", color=RUN_COLOUR, label="data")
        xs = np.geomspace(fit.x.min(), fit.x.max(), 50)
        ax.loglog(xs, fit.predict(xs), "--", color=REF_COLOUR, lw=1.0,
                  label=f"fit: order {fit.order:.2f}")
        ax.set_xlabel(xname)
        ax.set_ylabel(yname)
        ax.legend(loc="best")
        _title(ax, title)
    return fig


def plot_trade(tr, conv, title=""):
    """Left: error against time (log-log), one labelled marker per run (gid "runs"), the
    Pareto front as a line (gid "front"). Right (when a resolution key was varied): the error
    against it, one line per combination of the other keys, with the fitted order."""
    import numpy as np
    ncols = 2 if conv else 1
    fig, axes = figure(1, ncols, size=(5.6 * ncols, 4.4))
    ax = axes[0, 0]
    with matplotlib.rc_context(STYLE):
        ax.loglog(tr.t, tr.e, "o", color=RUN_COLOUR, ms=5, gid="runs", label="runs")
        f = tr.front
        ax.loglog(tr.t[f], tr.e[f], "-", color=REF_COLOUR, lw=1.0, gid="front",
                  label="Pareto front")
        for k, (x, y, lab) in enumerate(zip(tr.t, tr.e, tr.marks)):  # alternate above/below
            ax.annotate(lab, (x, y), xytext=(4, 3 if k % 2 == 0 else -8),
                        textcoords="offset points", fontsize=6)
        ax.set_xlabel(f"{tr.time}{unit_of(tr.time)}")
        ax.set_ylabel(f"{tr.error}{unit_of(tr.error) or ' [-]'}")
        ax.legend(loc="lower left", title=f"labels: {', '.join(tr.keys)}", title_fontsize=7)
        _title(ax, title)
        if conv:
            ax2 = axes[0, 1]
            c = conv[0]
            for k, (name, fit, x, e) in enumerate(c.groups):
                colour = f"C{k % 10}"
                text = name or "runs"
                if fit is not None:
                    text += f": order {fit.order:.2f}"
                    xs = np.geomspace(x.min(), x.max(), 50)
                    ax2.loglog(xs, fit.predict(xs), "--", color=colour, lw=0.8)
                ax2.loglog(x, e, "o", color=colour, ms=4, label=text, gid=f"convergence{k}")
            ax2.set_xlabel(c.key)
            ax2.set_ylabel(f"{tr.error}{unit_of(tr.error) or ' [-]'}")
            ax2.legend(loc="best", fontsize=6)
    return fig


def unit_of(column):
    """' [unit]' guessed from a column name suffix (x_m -> m, u_m_s -> m/s, force_x_N -> N)."""
    c = column
    for suffix, unit in (("_m_s", "m/s"), ("_rad_s", "rad/s"), ("_m", "m"), ("_N", "N"),
                         ("_n", "N"), ("_Pa", "Pa"), ("_s", "s"), ("_rad", "rad")):
        if c.endswith(suffix):
            return f" [{unit}]"
    return ""
