"""kelp-post command line: one command, one subcommand per figure or table.

User errors (missing or malformed file, missing column or dataset, bad option value)
print ``kelp-post: error: <message>`` on stderr and exit with status 2.
"""

import argparse
import sys

import numpy as np

from . import __version__
from . import convergence, metrics, numbers, phase, posture, series, spectrum, stokes, trade
from .io import PostError, Source, gauge_path, load_run, output_dir, read_csv, write_csv

PROG = "kelp-post"


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, as argparse does, but without usage noise
        self.print_usage(sys.stderr)
        self.exit(2, f"{PROG}: error: {message}\n")


def _positive(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: '{text}'") from None
    if not v > 0:
        raise argparse.ArgumentTypeError(f"must be positive: '{text}'")
    return v


def _common(p, stem=True):
    p.add_argument("--out", metavar="DIR",
                   help="output directory (default: the run directory, or the input file's)")
    p.add_argument("--pdf", action="store_true", help="also write a PDF next to the PNG")
    p.add_argument("--title", default="", help="figure title")
    if stem:
        p.add_argument("--stem", metavar="NAME",
                       help="stem name in results.h5 (default: the first stem)")


def _report(paths):
    for p in paths:
        print(f"wrote {p}")


def _safe(name):
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


# ------------------------------------------------------------------- posture
def cmd_posture(a):
    if a.period is not None and a.t0 is not None:
        raise PostError("--t0 and --period exclude each other (--period draws [t1 - T, t1])")
    run = load_run(a.run_dir)
    stem = run.stem(a.stem)
    t0, t1 = posture.window(stem.time, a.t0, a.t1, a.period)
    idx = posture.frames(stem.time, t0, t1, a.count)
    ref = None
    if a.reference_tips and a.measured:
        raise PostError("--measured and --reference-tips exclude each other")
    tips = a.measured or a.reference_tips
    if tips:
        tab = read_csv(tips)
        i, j = posture.plane_axes(a.plane)
        ref = (tab.get(f"{'xyz'[i]}_m"), tab.get(f"{'xyz'[j]}_m"))
    from . import plotting
    fig = plotting.plot_posture(stem, idx, a.plane, ref,
                                a.title or f"{run.attrs.get('case_name', '')}: stem '{stem.name}'",
                                "measured tip" if a.measured else "reference tip")
    out = output_dir(a.out, run.directory)
    _report(plotting.save(fig, out, f"posture_{_safe(stem.name)}", a.pdf))


# -------------------------------------------------------------------- series
def cmd_series(a):
    run = load_run(a.run_dir)
    stem = run.stem(a.stem)
    t, s = series.stem_series(stem)
    ref = series.reference_series(read_csv(a.reference)) if a.reference else None
    from . import plotting
    fig = plotting.plot_series(t, s, series.PANELS, ref,
                               a.title or f"{run.attrs.get('case_name', '')}: stem '{stem.name}'")
    out = output_dir(a.out, run.directory)
    _report(plotting.save(fig, out, f"series_{_safe(stem.name)}", a.pdf))


# ------------------------------------------------------------------ spectrum
def cmd_spectrum(a):
    if len(a.source) > 1:
        return _spectra(a)
    src = Source(a.source[0], a.stem)
    t, y = src.series(a.column)
    window = a.window or ("none" if a.period else "hann")
    spec = spectrum.amplitude_spectrum(t, y, a.period, window)
    peaks = spectrum.find_peaks(spec, a.peaks)
    if spec.resampled:
        print("note: unevenly sampled input, interpolated onto a uniform grid")
    how = f"{spec.periods} whole periods of {a.period:g} s" if spec.periods else \
        f"{window} window"
    print(f"{a.column}: {spec.duration:g} s analysed ({how}), df = {spec.df:.6g} Hz, "
          f"mean removed = {spec.mean:.6g}")
    from . import plotting
    print(spectrum.peaks_text(peaks, plotting.unit_of(a.column).strip(" []")))
    fig = plotting.plot_spectrum(spec, peaks, a.column, plotting.unit_of(a.column), a.title)
    out = output_dir(a.out, src.directory)
    _report(plotting.save(fig, out, f"spectrum_{_safe(a.column)}", a.pdf))


def _labels(a, n):
    if a.labels is None:
        return [str(s) for s in a.source]
    labels = a.labels.split(",")
    if len(labels) != n:
        raise PostError(f"--labels has {len(labels)} names for {n} sources")
    return labels


def _spectra(a):
    """Several sources: their spectra overlaid in one figure, peaks printed per source."""
    from . import plotting
    labels = _labels(a, len(a.source))
    window = a.window or ("none" if a.period else "hann")
    specs = []
    for path, label in zip(a.source, labels):
        t, y = Source(path, a.stem).series(a.column)
        spec = spectrum.amplitude_spectrum(t, y, a.period, window)
        specs.append(spec)
        print(f"{label}: {a.column}, {spec.duration:g} s analysed, df = {spec.df:.6g} Hz")
        print(spectrum.peaks_text(spectrum.find_peaks(spec, a.peaks),
                                  plotting.unit_of(a.column).strip(" []")))
    fig = plotting.plot_spectra(specs, labels, a.column, plotting.unit_of(a.column), a.title)
    out = output_dir(a.out, Source(a.source[0], a.stem).directory)
    _report(plotting.save(fig, out, f"spectra_{_safe(a.column)}", a.pdf))


# -------------------------------------------------------------------- stokes
def cmd_stokes(a):
    """Phase-averaged eta and u of several runs' gauges against second-order Stokes."""
    labels = _labels(a, len(a.source))
    rows = []
    for path, label in zip(a.source, labels):
        te, ze = Source(gauge_path(path, a.eta_gauge)).series(a.eta_column)
        tu, uu = Source(gauge_path(path, a.u_gauge)).series(a.u_column)
        b = phase.boundaries_from_period(te, a.period, a.t0)
        e = phase.phase_average(te, ze - a.depth, b, a.bins)
        u = phase.phase_average(tu, uu, b, a.bins)
        shift = stokes.crest_phase(e.phase, e.mean - e.mean.mean())
        ph = (e.phase - shift) % 1.0
        order = ph.argsort()
        rows.append((f"{label} ({e.n_cycles} cycles)", ph[order], e.mean[order], u.mean[order]))
        print(f"{label}: {e.n_cycles} cycles; eta {e.mean.min():.4g} .. {e.mean.max():.4g} m "
              f"(H {e.mean.max() - e.mean.min():.4g} m), u {u.mean.min():.4g} .. "
              f"{u.mean.max():.4g} m/s; crest at t/T = {shift:.3f} moved to 0")
    phi = (0.5 + np.arange(200)) / 200
    theory = (phi, stokes.eta(phi, a.height, a.period, a.depth),
              stokes.velocity(phi, a.height, a.period, a.depth, a.u_z))
    from . import plotting
    fig = plotting.plot_stokes(rows, theory, a.title or
                               f"H = {a.height:g} m, T = {a.period:g} s, h = {a.depth:g} m, "
                               f"u at z = {a.u_z:g} m")
    out = output_dir(a.out, a.source[0])
    _report(plotting.save(fig, out, "stokes_eta_u", a.pdf))


# --------------------------------------------------------------------- field
def _field_run(a):
    from . import field
    run = load_run(a.run_dir)
    return field, run, run.stem(a.stem), field.kelp_program(a.kelp)


def _save_field(a, run, stem, what, draw, default_title):
    """Draws a field figure (draw(title) -> Figure) into WHAT_<stem>.png."""
    fig = draw(a.title or f"{run.attrs.get('case_name', '')}: {default_title}")
    _report(plotting_module().save(fig, output_dir(a.out, run.directory),
                                   f"{what}_{_safe(stem.name)}", a.pdf))


def plotting_module():
    from . import plotting
    return plotting


def cmd_sensu(a):
    field, run, stem, kelp = _field_run(a)
    t1 = a.t1
    t0 = a.t0 if a.period is None else (
        (t1 if t1 is not None else field.fluid_info(run.directory).times[-1]) - a.period)
    sn = field.sensu(kelp, run.directory, stem, t0, t1)
    rel = sn.relative
    print(f"sensu: {sn.time.size} instants ({int(sn.forward.sum())} forward, "
          f"{int((~sn.forward).sum())} recoil), u_fluid - u_stem from {rel.min():.4g} to "
          f"{rel.max():.4g} m/s")
    _save_field(a, run, stem, "sensu", lambda title: plotting_module().plot_sensu(sn, title),
                f"stem '{stem.name}', t = {sn.time[0]:.4g}-{sn.time[-1]:.4g} s")


def cmd_vorticity(a):
    field, run, stem, kelp = _field_run(a)
    if a.times:
        times = a.times
    else:
        t_end = field.fluid_info(run.directory).times[-1]
        t0 = None if a.period is None else t_end - a.period
        times = field.two_postures(field.sensu(kelp, run.directory, stem, t0, None))
        print(f"postures: flow and stem together at t = {times[0]:.4g} s, most different at "
              f"t = {times[1]:.4g} s")
    planes = field.vorticity_planes(kelp, run.directory, stem, times, a.half_width)
    for p in planes:
        w = p.omega_y[np.isfinite(p.omega_y)]
        print(f"t = {p.time:.4g} s: omega_y from {w.min():.4g} to {w.max():.4g} 1/s")
    _save_field(a, run, stem, "vorticity",
                lambda title: plotting_module().plot_vorticity(planes, title),
                f"y-vorticity on the xz plane of stem '{stem.name}'")
    if a.heights:
        slices = field.vorticity_slices(kelp, run.directory, stem, times, a.heights,
                                        a.half_width)
        _save_field(a, run, stem, "vorticity_xy",
                    lambda title: plotting_module().plot_vorticity_slices(slices, title),
                    f"z-vorticity on xy slices around stem '{stem.name}'")


def cmd_render(a):
    if a.phases < 1:
        raise PostError(f"--phases must be at least 1, got {a.phases}")
    field, run, stem, kelp = _field_run(a)
    xr = None
    if a.xlim:
        try:
            xr = tuple(float(v) for v in a.xlim.split(","))
        except ValueError:
            xr = ()
        if len(xr) != 2 or not xr[0] < xr[1]:
            raise PostError(f"--xlim needs X0,X1 with X0 < X1, got '{a.xlim}'")
    r = field.render(kelp, run.directory, stem, a.period, a.phases, xr)
    print(f"render: {len(r.time)} phases, t = {r.time[0]:.4g}-{r.time[-1]:.4g} s, surface "
          f"{np.nanmin(r.surface):.4g} .. {np.nanmax(r.surface):.4g} m")
    _save_field(a, run, stem, "render", lambda title: plotting_module().plot_render(r, title),
                f"free surface and stem '{stem.name}' over a period of {a.period:g} s")


# --------------------------------------------------------------------- phase
def cmd_phase(a):
    src = Source(a.source, a.stem)
    t, y = src.series(a.column)
    if a.period:
        b = phase.boundaries_from_period(t, a.period, a.t0)
    else:
        csrc = Source(a.crossings_file, a.stem) if a.crossings_file else src
        tc, yc = csrc.series(a.crossings)
        b = phase.boundaries_from_crossings(tc, yc, a.t0, a.hysteresis)
    avg = phase.phase_average(t, y, b, a.bins)
    print(f"{a.column}: {avg.n_cycles} cycles, mean period {avg.mean_period:.6g} s, "
          f"mean cycle range {avg.mean.min():.6g} .. {avg.mean.max():.6g}, "
          f"max std {avg.std.max():.6g}")
    from . import plotting
    fig = plotting.plot_phase(avg, a.column, plotting.unit_of(a.column), a.spread, a.title)
    out = output_dir(a.out, src.directory)
    _report(plotting.save(fig, out, f"phase_{_safe(a.column)}", a.pdf))


# -------------------------------------------------------------------- cycles
def cmd_cycles(a):
    src = Source(a.source, a.stem)
    rows = []
    for col in a.column:
        t, y = src.series(col)
        b = phase.boundaries_from_period(t, a.period, a.t0)
        c = phase.cycle_statistics(t, y, b)
        for k in range(c.start.size):
            rows.append([col, k + 1, c.start[k], c.end[k], c.max[k], c.min[k], c.range[k],
                         c.mean[k], c.rms[k]])
        print(f"{col}: {c.start.size} cycles of {a.period:g} s from {b[0]:g} s")
        print("| cycle | t [s] | max | min | range | mean | rms |")
        print("|---|---|---|---|---|---|---|")
        for k in range(c.start.size):
            print(f"| {k + 1} | {c.start[k]:.4g}–{c.end[k]:.4g} | {c.max[k]:.4g} | "
                  f"{c.min[k]:.4g} | {c.range[k]:.4g} | {c.mean[k]:.4g} | {c.rms[k]:.4g} |")
        if c.start.size > 1:
            r = c.range
            print(f"range: mean {r.mean():.4g}, spread (max - min) {r.max() - r.min():.4g} "
                  f"= {100 * (r.max() - r.min()) / abs(r.mean()):.2g} % of the mean")
    out = output_dir(a.out, src.directory)
    write_csv(out / "cycles.csv",
              ["column", "cycle", "start_s", "end_s", "max", "min", "range", "mean", "rms"], rows)
    _report([out / "cycles.csv"])


# ------------------------------------------------------------------- compare
def cmd_compare(a):
    src = Source(a.source, a.stem)
    t, y = src.series(a.column)
    ref_col = a.ref_column or a.column
    ref = read_csv(a.reference)
    tr, yr = ref.time, ref.get(ref_col)
    cmp = metrics.compare(t, y, tr, yr, metrics.parse_align(a.align), a.max_shift)
    pairs = cmp.metrics()
    out = output_dir(a.out, src.directory)
    write_csv(out / "metrics.csv", ["metric", "value"], pairs)
    md = metrics.metrics_markdown(pairs, f"{a.source}:{a.column}", f"{a.reference}:{ref_col}")
    (out / "metrics.md").write_text(md)
    print(md, end="")
    _report([out / "metrics.csv", out / "metrics.md"])
    from . import plotting
    fig = plotting.plot_compare(cmp, a.column, ref_col, plotting.unit_of(a.column), a.title)
    _report(plotting.save(fig, out, f"compare_{_safe(a.column)}", a.pdf))


# ------------------------------------------------------------------- numbers
def cmd_numbers(a):
    case = numbers.read_case(a.case)
    stem = numbers.pick_stem(case, a.stem)
    period = a.period
    if a.velocity_from:
        tab = read_csv(a.velocity_from)
        u_w, t_meas, ncyc = numbers.velocity_from_gauge(tab.time, tab.get(a.column))
        print(f"U_w = {u_w:.6g} m/s measured from {a.velocity_from}:{a.column} as half the "
              f"mean peak-to-peak over {ncyc} cycles (mean period {t_meas:.6g} s)")
        if period is None:
            period = t_meas
            print(f"T = {period:.6g} s taken from the gauge's up-crossings")
    else:
        u_w = a.velocity
    if period is None:
        raise PostError("--period is required with --velocity")
    rho = a.fluid_density if a.fluid_density is not None else (case.fluid_density or 1000.0)
    length = None
    if a.length_scale == "submerged":
        length = numbers.submerged_length(stem, a.water_depth if a.water_depth is not None
                                          else case.water_depth)
    res = numbers.dimensionless(stem, u_w, period, rho, a.viscosity, case.gravity, length)
    md = numbers.numbers_table(res, f"Dimensionless numbers (Luhar & Nepf 2016), case "
                                    f"'{case.name}', stem '{stem.name}', "
                                    f"l = {a.length_scale} length")
    print(md, end="")
    if a.out:
        out = output_dir(a.out, a.case)
        p = out / "numbers.md"
        p.write_text(md)
        _report([p])


# --------------------------------------------------------------- convergence
def cmd_convergence(a):
    tab = read_csv(a.table)
    fit = convergence.fit_order(tab.get(a.x), tab.get(a.y), a.last)
    print(f"fitted order p = {fit.order:.2f}  ({a.y} ≈ {fit.constant:.4g} * {a.x}^-p, "
          f"least squares in log-log over {fit.x.size} points)")
    from . import plotting
    xl = f"{a.x}{plotting.unit_of(a.x) or ' [-]'}"
    yl = f"{a.y}{plotting.unit_of(a.y)}"
    fig = plotting.plot_convergence(fit, xl, yl, a.title)
    out = output_dir(a.out, a.table)
    _report(plotting.save(fig, out, f"convergence_{_safe(a.y)}", a.pdf))


# --------------------------------------------------------------------- trade
def cmd_trade(a):
    sw = trade.read_sweep(a.sweep)
    tr = trade.trade(sw, a.error, a.time)
    conv = trade.convergence_along(sw, tr)
    print(trade.front_text(tr))
    for c in conv:
        for name, fit, _, _ in c.groups:
            if fit is not None:
                print(f"fitted order along {c.key} ({name or 'all runs'}): p = {fit.order:.2f}")
    from . import plotting
    fig = plotting.plot_trade(tr, conv, a.title)
    out = output_dir(a.out, sw.path)
    _report(plotting.save(fig, out, f"trade_{_safe(tr.error)}", a.pdf))


# -------------------------------------------------------------------- parser
def build_parser():
    p = _Parser(prog=PROG, description="Post-processing of kelp runs: figures, spectra, "
                "phase averages, error metrics, dimensionless numbers. "
                "See docs/POSTPROCESSING.md.")
    p.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    s = sub.add_parser("posture", help="stem centrelines at many instants (faded)",
                       description="Stem centreline in a plane at many instants over a time "
                       "window or the last period; older instants fade, tips are solid dots.")
    s.add_argument("run_dir", metavar="RUN_DIR", help="run directory (or its results.h5)")
    _common(s)
    s.add_argument("--t0", type=float, help="window start [s] (default: first frame)")
    s.add_argument("--t1", type=float, help="window end [s] (default: last frame)")
    s.add_argument("--period", type=_positive, metavar="T",
                   help="draw the last period [t1 - T, t1] instead of --t0")
    s.add_argument("--count", type=int, default=12, metavar="K",
                   help="number of instants (default 12)")
    s.add_argument("--plane", default="xz", choices=sorted(posture.PLANES),
                   help="projection plane (default xz)")
    s.add_argument("--reference-tips", metavar="REF.csv",
                   help="reference tip positions, CSV with x_m,z_m columns (hollow rings)")
    s.add_argument("--measured", metavar="FILE.csv",
                   help="measured tip positions, CSV with x_m,z_m columns (hollow rings, "
                        "labelled 'measured tip')")
    s.set_defaults(func=cmd_posture)

    s = sub.add_parser("series", help="tip displacement x, z and total horizontal force",
                       description="Time series of tip displacement x and z (relative to "
                       "the first frame) and the total horizontal force (sum of force x over "
                       "segments), stacked. A reference CSV (time_s and any of dx_m, dz_m, "
                       "fx_N) is overlaid.")
    s.add_argument("run_dir", metavar="RUN_DIR", help="run directory (or its results.h5)")
    _common(s)
    s.add_argument("--reference", metavar="REF.csv", help="reference series to overlay")
    s.set_defaults(func=cmd_series)

    s = sub.add_parser("spectrum", help="single-sided amplitude spectrum of a column",
                       description="Amplitude-correct single-sided spectrum (a sine of "
                       "amplitude A peaks at A) over the last whole number of periods, or "
                       "windowed (default hann). The mean is removed first.")
    s.add_argument("source", metavar="FILE_OR_RUN", nargs="+",
                   help="CSV file, results.h5 or run directory; several: spectra overlaid")
    _common(s)
    s.add_argument("--column", required=True, metavar="COL", help="column to analyse")
    s.add_argument("--labels", metavar="A,B,...", help="legend names of several sources")
    g = s.add_mutually_exclusive_group()
    g.add_argument("--period", type=_positive, metavar="T",
                   help="trim to the last whole number of periods T [s] (no window)")
    g.add_argument("--window", choices=sorted(spectrum.WINDOWS),
                   help="window over the whole record (default hann without --period)")
    s.add_argument("--peaks", type=int, default=5, help="peaks to label and print (default 5)")
    s.set_defaults(func=cmd_spectrum)

    s = sub.add_parser("stokes", help="phase-averaged eta and u of runs against Stokes",
                       description="Phase-averaged surface elevation and horizontal velocity "
                       "of one or more runs (their gauges), each shifted to put its crest at "
                       "phase 0, overlaid on second-order Stokes theory.")
    s.add_argument("source", metavar="RUN_DIR", nargs="+", help="run directories")
    _common(s, stem=False)
    s.add_argument("--labels", metavar="A,B,...", help="legend names of the sources")
    s.add_argument("--period", type=_positive, required=True, metavar="T", help="wave period [s]")
    s.add_argument("--height", type=_positive, required=True, metavar="H", help="wave height [m]")
    s.add_argument("--depth", type=_positive, required=True, metavar="h",
                   help="still-water depth [m] (eta = surface z - h)")
    s.add_argument("--u-z", type=float, required=True, metavar="Z",
                   help="height of the velocity gauge above the bed [m]")
    s.add_argument("--eta-gauge", required=True, metavar="NAME",
                   help="the elevation gauge: RUN_DIR/gauge_NAME.csv")
    s.add_argument("--u-gauge", required=True, metavar="NAME",
                   help="the velocity gauge: RUN_DIR/gauge_NAME.csv")
    s.add_argument("--eta-column", default="surface_z_m",
                   help="surface column (default surface_z_m, the elevation gauges' column)")
    s.add_argument("--u-column", default="vx_m_s", help="velocity column (default vx_m_s)")
    s.add_argument("--t0", type=float, help="ignore cycles starting before t0 [s]")
    s.add_argument("--bins", type=int, default=50, help="phase bins per cycle (default 50)")
    s.set_defaults(func=cmd_stokes)

    def field_parser(name, help_text, description):
        f = sub.add_parser(name, help=help_text, description=description)
        f.add_argument("run_dir", metavar="RUN_DIR", help="a fluid run with a stem "
                       "(fluid.h5 and results.h5)")
        _common(f)
        f.add_argument("--kelp", metavar="PATH",
                       help="the kelp program (default $KELP_BIN, else build/tools/kelp)")
        return f

    s = field_parser("sensu", "relative velocity along the stem over a swing (folding fan)",
                     "u_fluid - u_stem (x) at every segment centre (the fluid sampled there "
                     "by kelp sample, the stem's own segment velocity), drawn on the stem's "
                     "centrelines of the forward swing (tip moving in +x) and the recoil swing.")
    s.add_argument("--t0", type=float, help="window start [s] (default: first frame)")
    s.add_argument("--t1", type=float, help="window end [s] (default: last frame)")
    s.add_argument("--period", type=_positive, metavar="T",
                   help="draw the last period [t1 - T, t1] instead of --t0")
    s.set_defaults(func=cmd_sensu)

    s = field_parser("vorticity", "y-vorticity on the stem's xz plane with its centreline",
                     "omega_y (kelp sample --plane) on the xz plane through the stem's base "
                     "at chosen times, or at the study's two postures: flow and stem moving "
                     "together, and their velocities most different (least and most mean "
                     "|u_fluid - u_stem| over the stem).")
    s.add_argument("--times", type=lambda v: [float(x) for x in v.split(",")],
                   metavar="T1,T2,...", help="times [s] (default: the two postures)")
    s.add_argument("--period", type=_positive, metavar="T",
                   help="look for the two postures in the last period only")
    s.add_argument("--half-width", type=_positive, metavar="W",
                   help="x (and y) within W of the base [m] (default 1.2 stem lengths)")
    s.add_argument("--heights", type=lambda v: [float(x) for x in v.split(",")],
                   metavar="Z1,Z2,...", help="also omega_z on xy slices at these heights "
                   "above the bed [m] (3D runs), vorticity_xy_<stem>.png")
    s.set_defaults(func=cmd_vorticity)

    s = field_parser("render", "free surface and stem posture at phases of a cycle",
                     "The free surface along x through the stem's base (kelp sample "
                     "elevation) with the water shaded, and the stem's centreline, at "
                     "--phases equally spaced phases of the last period of the fluid record.")
    s.add_argument("--period", type=_positive, required=True, metavar="T", help="wave period [s]")
    s.add_argument("--phases", type=int, default=5, metavar="K", help="panels (default 5)")
    s.add_argument("--xlim", metavar="X0,X1",
                   help="x range [m] (default the base +- 4 stem lengths, within the fluid)")
    s.set_defaults(func=cmd_render)

    s = sub.add_parser("phase", help="phase average over cycles (mean and spread)",
                       description="Phase average over cycles of a given period or between "
                       "zero up-crossings of a reference signal; mean with ±1 std band or "
                       "min-max against t/T.")
    s.add_argument("source", metavar="FILE_OR_RUN", help="CSV file, results.h5 or run directory")
    _common(s)
    s.add_argument("--column", required=True, metavar="COL", help="column to average")
    g = s.add_mutually_exclusive_group(required=True)
    g.add_argument("--period", type=_positive, metavar="T", help="cycle period [s]")
    g.add_argument("--crossings", metavar="COL2",
                   help="cycles between zero up-crossings (about the mean) of this column")
    s.add_argument("--crossings-file", metavar="FILE_OR_RUN",
                   help="take COL2 from this source instead of FILE_OR_RUN")
    s.add_argument("--hysteresis", type=float, default=0.5, metavar="H",
                   help="crossings: Schmitt band +-H*std of COL2 against noise (default 0.5)")
    s.add_argument("--t0", type=float, help="ignore cycles starting before t0 [s]")
    s.add_argument("--bins", type=int, default=50, help="phase bins per cycle (default 50)")
    s.add_argument("--spread", choices=("std", "minmax"), default="std",
                   help="band: ±1 standard deviation (default) or min-max")
    s.set_defaults(func=cmd_phase)

    s = sub.add_parser("cycles", help="max, min, range, mean and rms per cycle of columns",
                       description="Per cycle [t0 + kT, t0 + (k+1)T] of each --column: the "
                       "extremes of its samples, their range and the time-averaged mean and "
                       "rms; prints a table per column and writes cycles.csv.")
    s.add_argument("source", metavar="FILE_OR_RUN", help="CSV file, results.h5 or run directory")
    _common(s)
    s.add_argument("--column", required=True, action="append", metavar="COL",
                   help="column (repeat for several)")
    s.add_argument("--period", required=True, type=_positive, metavar="T", help="cycle period [s]")
    s.add_argument("--t0", type=float, help="first cycle's start [s] (default: the record's)")
    s.set_defaults(func=cmd_cycles)

    s = sub.add_parser("compare", help="error metrics against a reference series",
                       description="RMSE, MAE and max/min/peak-to-peak of run and reference "
                       "after time alignment, on the run's samples in the overlap; writes "
                       "metrics.csv, metrics.md and compare_COL.png.")
    s.add_argument("source", metavar="RUN_OR_CSV", help="CSV file, results.h5 or run directory")
    s.add_argument("reference", metavar="REF.csv", help="reference CSV with a time_s column")
    _common(s)
    s.add_argument("--column", required=True, metavar="COL", help="run column")
    s.add_argument("--ref-column", metavar="COL", help="reference column (default: --column)")
    s.add_argument("--align", default="none", metavar="none|xcorr|shift=SECONDS",
                   help="time alignment of the reference (default none)")
    s.add_argument("--max-shift", type=_positive, metavar="SECONDS",
                   help="xcorr: search only |shift| <= SECONDS (under half a period "
                        "for periodic signals)")
    s.set_defaults(func=cmd_compare)

    s = sub.add_parser("numbers", help="dimensionless numbers Ca, B, L, KC, Re",
                       description="Dimensionless numbers after Luhar & Nepf (2016) for a "
                       "stem of a case file in oscillatory flow of amplitude U_w, period T.")
    s.add_argument("case", metavar="CASE.xml", help="kelp case file")
    s.add_argument("--stem", metavar="NAME", help="stem name (default: the first)")
    g = s.add_mutually_exclusive_group(required=True)
    g.add_argument("--velocity", type=_positive, metavar="U_W",
                   help="orbital velocity amplitude U_w [m/s]")
    g.add_argument("--velocity-from", metavar="GAUGE.csv",
                   help="measure U_w as half the mean peak-to-peak of a gauge column")
    s.add_argument("--column", default="vx_m_s",
                   help="gauge column (default vx_m_s, a velocity gauge's horizontal velocity)")
    s.add_argument("--period", type=_positive, metavar="T",
                   help="wave period [s] (with --velocity-from: default from up-crossings)")
    s.add_argument("--fluid-density", type=_positive, metavar="RHO",
                   help="fluid density [kg/m^3] (default: case <buoyancy>, else 1000)")
    s.add_argument("--viscosity", type=_positive, default=1.0e-6, metavar="NU",
                   help="kinematic viscosity [m^2/s] (default 1.0e-6)")
    s.add_argument("--length-scale", choices=("stem", "submerged"), default="stem",
                   help="l = stem length, or the length below the water surface")
    s.add_argument("--water-depth", type=_positive, metavar="H",
                   help="still water depth [m] above the bed z = 0 (for submerged)")
    s.add_argument("--out", metavar="DIR", help="also write numbers.md into DIR")
    s.set_defaults(func=cmd_numbers)

    s = sub.add_parser("convergence", help="log-log error vs resolution with fitted order",
                       description="Least-squares fit of log(err) = log(C) - p log(x) and a "
                       "log-log plot; prints the observed order p.")
    s.add_argument("table", metavar="TABLE.csv", help="CSV with the resolution and error")
    _common(s, stem=False)
    s.add_argument("--x", required=True, metavar="COL", help="resolution column (N or dp)")
    s.add_argument("--y", required=True, metavar="COL", help="error column")
    s.add_argument("--last", type=int, metavar="K", help="fit only the last K rows (list the finest last)")
    s.set_defaults(func=cmd_convergence)

    s = sub.add_parser("trade", help="error against wall time of a kelp sweep, Pareto front",
                       description="A kelp sweep's error against its wall (or CPU) time, "
                       "log-log, one labelled marker per run and the Pareto front; and the "
                       "error against a varied resolution (segments, dp) with the fitted order.")
    s.add_argument("sweep", metavar="DIR", help="kelp sweep directory (or its sweep.csv)")
    _common(s, stem=False)
    s.add_argument("--error", metavar="COL",
                   help="error column (default: tip_error_rel, period_error_rel, then rmse_*)")
    s.add_argument("--time", default="wall_s", choices=("wall_s", "wall_min_s", "cpu_s"),
                   help="time column (default wall_s)")
    s.set_defaults(func=cmd_trade)
    return p


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        args.func(args)
    except PostError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
