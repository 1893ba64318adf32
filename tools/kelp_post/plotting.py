"""Figures for every subcommand, in one style. Uses matplotlib's object API with the
Agg canvas (no pyplot, no display needed)."""

from pathlib import Path

import matplotlib
import matplotlib.colors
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


def plot_posture(stem, indices, plane="xz", ref_tips=None, title="", ref_label="reference tip"):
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
                    label=ref_label)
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


# ------------------------------------------------------------- field figures
def _centreline(ax, nodes, **kw):
    ax.plot(nodes[:, 0], nodes[:, 2], color=kw.pop("color", "black"), **kw)
    ax.plot(nodes[-1, 0], nodes[-1, 2], "o", color="black", ms=3.5)


def plot_sensu(sn, title=""):
    """Folding fan: the stem's centrelines of the forward and the recoil swing, each
    segment coloured by u_fluid - u_stem (x), so colour is drawn only where the stem passes."""
    import numpy as np
    from matplotlib.collections import LineCollection
    rel = sn.relative
    vmax = float(np.nanmax(np.abs(rel))) if np.any(np.isfinite(rel)) else 1.0
    vmax = vmax if vmax > 0 else 1.0
    fig, axes = figure(1, 2, size=(6.4, 4.2), sharey=True)
    nodes = sn.nodes
    pad_z = 0.05 * np.ptp(nodes[..., 2])
    pad_x = 0.1 * np.ptp(nodes[..., 0]) or pad_z
    with matplotlib.rc_context(STYLE):
        for ax, sel, name in ((axes[0, 0], sn.forward, "forward swing (tip u > 0)"),
                              (axes[0, 1], ~sn.forward, "recoil swing (tip u < 0)")):
            segs = [np.stack([nodes[f, k, [0, 2]], nodes[f, k + 1, [0, 2]]])
                    for f in np.flatnonzero(sel) for k in range(nodes.shape[1] - 1)]
            vals = rel[sel].ravel()
            lc = LineCollection(segs, cmap="coolwarm", linewidths=2.5,
                                norm=matplotlib.colors.Normalize(-vmax, vmax))
            lc.set_array(vals)
            ax.add_collection(lc)
            ax.plot(nodes[0, 0, 0], nodes[0, 0, 2], "s", color="0.3", ms=5)
            ax.set_xlim(nodes[..., 0].min() - pad_x, nodes[..., 0].max() + pad_x)
            ax.set_ylim(nodes[..., 2].min() - pad_z, nodes[..., 2].max() + pad_z)
            ax.set_xlabel("x [m] (scale not z's)")
            ax.set_title(f"{name}: {int(sel.sum())} instants", loc="left")
        axes[0, 0].set_ylabel("z [m]")
        cb = fig.colorbar(lc, ax=axes[0, :], shrink=0.9)
        cb.set_label("u_fluid - u_stem (x) [m/s]")
        if title:
            fig.suptitle(title, x=0.02, ha="left", fontsize=9)
    return fig


def plot_vorticity(planes, title=""):
    """omega_y on the xz plane at each time, with the stem's centreline."""
    import numpy as np
    finite = [np.abs(p.omega_y[np.isfinite(p.omega_y)]) for p in planes]
    vmax = max((float(f.max()) for f in finite if f.size), default=1.0) or 1.0
    fig, axes = figure(len(planes), 1, size=(6.0, 2.6 * len(planes) + 0.6), sharex=True)
    with matplotlib.rc_context(STYLE):
        for ax, p in zip(axes[:, 0], planes):
            ax.grid(False)
            m = ax.pcolormesh(p.x, p.z, p.omega_y, cmap="RdBu_r", vmin=-vmax, vmax=vmax,
                              shading="nearest")
            _centreline(ax, p.nodes, lw=2.0)
            ax.set_xlim(p.x[0], p.x[-1])
            ax.set_ylim(p.z[0], p.z[-1])
            ax.set_aspect("equal", adjustable="box")
            ax.set_ylabel("z [m]")
            ax.set_title(f"t = {p.time:.4g} s", loc="left")
        axes[-1, 0].set_xlabel("x [m]")
        cb = fig.colorbar(m, ax=axes[:, 0], shrink=0.9)
        cb.set_label("vorticity ω_y [1/s]")
        if title:
            fig.suptitle(title, x=0.02, ha="left", fontsize=9)
    return fig


def plot_vorticity_slices(slices, title=""):
    """omega_z on xy slices: one row per time, one column per height, the stem's centreline
    where it crosses the slice as a dot."""
    import numpy as np
    times = sorted({s.time for s in slices})
    heights = sorted({s.height for s in slices})
    finite = [np.abs(s.omega_z[np.isfinite(s.omega_z)]) for s in slices]
    vmax = max((float(f.max()) for f in finite if f.size), default=1.0) or 1.0
    fig, axes = figure(len(times), len(heights), size=(2.8 * len(heights) + 1.2,
                                                       2.6 * len(times) + 0.5),
                       sharex=True, sharey=True)
    with matplotlib.rc_context(STYLE):
        for s in slices:
            ax = axes[times.index(s.time), heights.index(s.height)]
            ax.grid(False)
            m = ax.pcolormesh(s.x, s.y, s.omega_z, cmap="RdBu_r", vmin=-vmax, vmax=vmax,
                              shading="nearest")
            ax.plot(*s.stem_xy, "o", color="black", ms=4)
            ax.set_xlim(s.x[0], s.x[-1])
            ax.set_ylim(s.y[0], s.y[-1])
            ax.set_aspect("equal", adjustable="box")
            ax.set_title(f"t = {s.time:.4g} s, z = {s.height:.3g} m", loc="left")
        for ax in axes[-1, :]:
            ax.set_xlabel("x [m]")
        for ax in axes[:, 0]:
            ax.set_ylabel("y [m]")
        cb = fig.colorbar(m, ax=axes, shrink=0.9)
        cb.set_label("vorticity ω_z [1/s]")
        if title:
            fig.suptitle(title, x=0.02, ha="left", fontsize=9)
    return fig


def plot_render(r, title=""):
    """Free surface (water shaded) and stem posture at each phase, one panel per phase."""
    import numpy as np
    k = len(r.time)
    fig, axes = figure(k, 1, size=(6.4, 1.35 * k + 0.7), sharex=True)
    top = float(np.nanmax(r.surface))
    z_hi = max(top, float(r.nodes[..., 2].max()))
    z_lo = r.bed
    with matplotlib.rc_context(STYLE):
        for i, ax in enumerate(axes[:, 0]):
            s = r.surface[i]
            ax.fill_between(r.x, z_lo, s, color="#9ecae1", lw=0)
            ax.plot(r.x, s, color="#08519c", lw=1.0)
            _centreline(ax, r.nodes[i], color="#006d2c", lw=2.2)
            ax.set_xlim(r.x[0], r.x[-1])
            ax.set_ylim(z_lo, z_hi + 0.08 * (z_hi - z_lo))
            ax.set_ylabel("z [m]")
            ax.text(0.01, 0.92, f"t/T = {r.phase[i]:.2f}  (t = {r.time[i]:.4g} s)",
                    transform=ax.transAxes, va="top", fontsize=8)
        axes[-1, 0].set_xlabel("x [m]")
        if title:
            fig.suptitle(title, x=0.02, ha="left", fontsize=9)
    return fig


def plot_stokes(rows, theory, title=""):
    """Phase-averaged eta and u of several runs (colours) and Stokes theory (black dashed).
    rows: (label, phase, eta, u); theory: (phase, eta, u)."""
    fig, axes = figure(2, 1, size=(6.0, 4.8), sharex=True)
    with matplotlib.rc_context(STYLE):
        for n, (label, ph, e, u) in enumerate(rows):
            axes[0, 0].plot(ph, e, color=f"C{n}", label=label)
            axes[1, 0].plot(ph, u, color=f"C{n}")
        axes[0, 0].plot(theory[0], theory[1], "--", color=REF_COLOUR, lw=1.0,
                        label="Stokes 2nd order")
        axes[1, 0].plot(theory[0], theory[2], "--", color=REF_COLOUR, lw=1.0)
        axes[0, 0].set_ylabel("η [m]")
        axes[1, 0].set_ylabel("u [m/s]")
        axes[1, 0].set_xlabel("phase t/T [-] (crest at 0)")
        axes[1, 0].set_xlim(0, 1)
        _legend_above(axes[0, 0], title)
    return fig


def plot_spectra(specs, labels, column, unit_label, title=""):
    """Amplitude spectra of several runs overlaid."""
    fig, axes = figure()
    ax = axes[0, 0]
    with matplotlib.rc_context(STYLE):
        fmax = 0.0
        for n, (spec, label) in enumerate(zip(specs, labels)):
            ax.plot(spec.freq, spec.amplitude, color=f"C{n}", lw=1.0, label=label)
            fmax = max(fmax, float(spec.freq[int(spec.amplitude[1:].argmax()) + 1]))
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"amplitude of {column}{unit_label}")
        ax.set_xlim(0, min(max(s.freq[-1] for s in specs), 5 * fmax if fmax > 0 else 1e9))
        ax.legend(loc="best")
        _title(ax, title or f"{column}: single-sided amplitude spectra")
    return fig
