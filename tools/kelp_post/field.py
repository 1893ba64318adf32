"""The fluid field of a coupled run around its stem, through `kelp sample` (the C++ SPH
interpolation of fluid.h5, docs/OUTPUT.md "Sampled fields"): the relative velocity along the
stem over the forward and the recoil swing (sensu), the y-vorticity on the stem's xz plane,
and the free surface along x at phases of a cycle. Returns arrays; never draws.

The kelp program is --kelp PATH, else $KELP_BIN, else build/tools/kelp of this source tree,
else `kelp` on PATH."""

import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .io import PostError, read_csv

FLUID_FILE = "fluid.h5"


def kelp_program(path=None):
    """The kelp executable to run `kelp sample` with."""
    for cand in (path, os.environ.get("KELP_BIN"),
                 Path(__file__).resolve().parents[2] / "build" / "tools" / "kelp"):
        if cand and Path(cand).is_file() and os.access(cand, os.X_OK):
            return str(cand)
    found = shutil.which("kelp")
    if found:
        return found
    raise PostError("the kelp program was not found (give --kelp PATH or set KELP_BIN; "
                    "build it with cmake --build build)")


@dataclass
class FluidInfo:
    times: np.ndarray   # frame times [s]
    dp: float
    x_range: tuple      # fluid extent in x over the first frame [m]
    z_top: float        # highest fluid particle over all frames [m]
    dimension: int      # 2 (x-z plane) or 3


def fluid_info(run_dir):
    import h5py
    path = Path(run_dir) / FLUID_FILE
    if not path.is_file():
        raise PostError(f"{FLUID_FILE} not found: {path} (a fluid run is needed)")
    try:
        with h5py.File(path, "r") as f:
            t = np.asarray(f["fluid/time"][:], dtype=float)
            if t.size == 0:
                raise PostError(f"{path}: no complete frame")
            fluid = np.asarray(f["fluid/kind"][:]) == 0
            pos = f["fluid/position"]
            x0 = np.asarray(pos[0][fluid, 0])
            z_top = max(float(np.asarray(pos[k][fluid, 2]).max()) for k in range(t.size))
            dp = float(f.attrs["dp"])
            dim = int(f.attrs["dimension"])
    except KeyError as exc:
        raise PostError(f"{path}: not a kelp fluid.h5 ({exc})") from None
    except OSError as exc:
        raise PostError(f"cannot read HDF5 file {path}: {exc}") from None
    return FluidInfo(t, dp, (float(x0.min()), float(x0.max())), z_top, dim)


def run_sample(kelp, run_dir, args, out_name):
    """Runs `kelp sample RUN_DIR ARGS --out TMP/out_name`; returns the output's path (in a
    temporary directory the caller removes) and the directory."""
    tmp = tempfile.TemporaryDirectory(prefix="kelp_post_")
    out = Path(tmp.name) / out_name
    cmd = [kelp, "sample", str(run_dir), *map(str, args), "--out", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        tmp.cleanup()
        msg = (r.stderr.strip().splitlines() or ["(no message)"])[0]
        raise PostError(f"kelp sample failed (exit {r.returncode}): {msg}")
    return out, tmp


def matching_frames(stem_time, fluid_times, t0=None, t1=None):
    """Stem frame indices at the fluid's frame times within [t0, t1] (a coupled run writes
    both at the same times)."""
    dt = np.median(np.diff(stem_time)) if stem_time.size > 1 else 1.0
    lo = -np.inf if t0 is None else t0 - 1e-9
    hi = np.inf if t1 is None else t1 + 1e-9
    idx = []
    for tf in fluid_times:
        if not lo <= tf <= hi:
            continue
        k = int(np.argmin(np.abs(stem_time - tf)))
        if abs(stem_time[k] - tf) <= 0.25 * dt + 1e-9 and (not idx or idx[-1] != k):
            idx.append(k)
    if not idx:
        raise PostError(f"no stem frame at the fluid's frame times in [{lo:g}, {hi:g}] s")
    return np.array(idx)


@dataclass
class Sensu:
    time: np.ndarray      # (F,) [s]
    nodes: np.ndarray     # (F, N+1, 3) centrelines [m]
    centres: np.ndarray   # (F, N, 3) segment centres [m]
    u_fluid: np.ndarray   # (F, N, 3) fluid velocity at the centres [m/s]
    u_stem: np.ndarray    # (F, N, 3) segment velocities [m/s]
    forward: np.ndarray   # (F,) bool: tip moving in +x (the forward swing); else recoil

    @property
    def relative(self):
        """u_fluid - u_stem, x component (F, N) [m/s]."""
        return self.u_fluid[:, :, 0] - self.u_stem[:, :, 0]


def sensu(kelp, run_dir, stem, t0=None, t1=None):
    """Fluid velocity at every segment centre at every fluid frame in [t0, t1] (one `kelp
    sample` call with a timed points file) against the stem's own segment velocity."""
    info = fluid_info(run_dir)
    idx = matching_frames(stem.time, info.times, t0, t1)
    t = stem.time[idx]
    centres = stem.position[idx]
    with tempfile.TemporaryDirectory(prefix="kelp_post_") as tmp:
        pts = Path(tmp) / "stem_points.csv"
        rows = [(t[f], *centres[f, k]) for f in range(idx.size) for k in range(centres.shape[1])]
        np.savetxt(pts, np.array(rows), delimiter=",", header="time_s,x_m,y_m,z_m",
                   comments="", fmt="%.12g")
        out, keep = run_sample(kelp, run_dir, ["--points", pts, "--quantity", "velocity"],
                               "stem_velocity.csv")
        try:
            tab = read_csv(out)
            order = np.argsort(tab.get("point"), kind="stable")
            u = np.stack([tab.get(f"u_{c}_m_s")[order] for c in "xyz"], axis=1)
        finally:
            keep.cleanup()
    u = u.reshape(idx.size, centres.shape[1], 3)
    u_stem = stem.velocity[idx]
    return Sensu(t, stem.nodes[idx], centres, u, u_stem, u_stem[:, -1, 0] >= 0)


def vorticity_plane(kelp, run_dir, a, b, c, nu, nv, times, component):
    """One `kelp sample --plane A B C NU NV --quantity vorticity` at `times`: the nodes
    (NV, NU, 3), that vorticity component and the fluid fraction (F, NV, NU), the times."""
    import h5py
    point = ",".join
    args = ["--plane", *(point(f"{v:.9g}" for v in p) for p in (a, b, c)), nu, nv,
            "--quantity", "vorticity", "--times", ",".join(f"{v:.12g}" for v in times)]
    out, keep = run_sample(kelp, run_dir, args, "plane.h5")
    try:
        with h5py.File(out, "r") as f:
            return (f["sample/points"][:], f["sample/vorticity"][..., component],
                    f["sample/fluid_fraction"][:], f["sample/time"][:])
    finally:
        keep.cleanup()


@dataclass
class VorticityPlane:
    time: float
    x: np.ndarray        # (NU,) [m]
    z: np.ndarray        # (NV,) [m]
    omega_y: np.ndarray  # (NV, NU) [1/s], NaN outside the water (S < 1/2)
    nodes: np.ndarray    # (N+1, 3) the stem's centreline at that time [m]


def vorticity_planes(kelp, run_dir, stem, times, half_width=None, spacing=None):
    """omega_y on the xz plane through the stem's base (x within half_width of it, from the
    bed of the stem to the highest water) at the fluid frames nearest `times`."""
    info = fluid_info(run_dir)
    base = stem.nodes[0, 0]
    length = float(stem.attr("length"))
    hw = half_width or 1.2 * length
    ds = spacing or 0.5 * info.dp
    x0, x1 = base[0] - hw, base[0] + hw
    z0, z1 = base[2], info.z_top + info.dp
    nu = int(min(401, max(11, round((x1 - x0) / ds) + 1)))
    nv = int(min(401, max(11, round((z1 - z0) / ds) + 1)))
    frames = sorted({int(np.argmin(np.abs(info.times - t))) for t in times})
    tf = info.times[frames]
    pts, w, s, ts = vorticity_plane(kelp, run_dir, (x0, base[1], z0), (x1, base[1], z0),
                                    (x0, base[1], z1), nu, nv, tf, 1)
    planes = []
    for k, t in enumerate(ts):
        om = np.where(s[k] >= 0.5, w[k], np.nan)
        j = int(np.argmin(np.abs(stem.time - t)))
        planes.append(VorticityPlane(float(t), pts[0, :, 0], pts[:, 0, 2], om, stem.nodes[j]))
    return planes


@dataclass
class VorticitySlice:
    time: float
    height: float        # z of the slice [m]
    x: np.ndarray        # (NU,) [m]
    y: np.ndarray        # (NV,) [m]
    omega_z: np.ndarray  # (NV, NU) [1/s], NaN outside the water
    stem_xy: tuple       # the stem's centreline at that height (NaN above the tip) [m]


def vorticity_slices(kelp, run_dir, stem, times, heights, half_width=None, spacing=None):
    """omega_z on horizontal (xy) slices at `heights` above the bed, x and y within
    half_width of the stem's base, at the fluid frames nearest `times` (3D runs only)."""
    info = fluid_info(run_dir)
    if info.dimension != 3:
        raise PostError("xy slices (--heights) need a 3D run; this fluid.h5 is "
                        f"{info.dimension}D (x-z plane)")
    base = stem.nodes[0, 0]
    hw = half_width or 1.2 * float(stem.attr("length"))
    ds = spacing or 0.5 * info.dp
    n = int(min(401, max(11, round(2 * hw / ds) + 1)))
    frames = sorted({int(np.argmin(np.abs(info.times - t))) for t in times})
    tf = info.times[frames]
    slices = []
    for z in heights:
        x0, x1, y0, y1 = base[0] - hw, base[0] + hw, base[1] - hw, base[1] + hw
        pts, w, s, ts = vorticity_plane(kelp, run_dir, (x0, y0, z), (x1, y0, z), (x0, y1, z),
                                        n, n, tf, 2)
        for k, t in enumerate(ts):
            nodes = stem.nodes[int(np.argmin(np.abs(stem.time - t)))]
            if nodes[0, 2] <= z <= nodes[-1, 2]:
                xy = (float(np.interp(z, nodes[:, 2], nodes[:, 0])),
                      float(np.interp(z, nodes[:, 2], nodes[:, 1])))
            else:
                xy = (np.nan, np.nan)
            slices.append(VorticitySlice(float(t), float(z), pts[0, :, 0], pts[:, 0, 1],
                                         np.where(s[k] >= 0.5, w[k], np.nan), xy))
    slices.sort(key=lambda sl: (sl.time, sl.height))
    return slices


def two_postures(sn):
    """The frames of the study's two postures: flow and stem moving together (the least mean
    |u_fluid - u_stem| over the stem) and their velocities most different (the most)."""
    m = np.nanmean(np.abs(sn.relative), axis=1)
    if not np.any(np.isfinite(m)):
        raise PostError("no fluid at the stem's segment centres: the relative velocity is "
                        "undefined")
    return float(sn.time[int(np.nanargmin(m))]), float(sn.time[int(np.nanargmax(m))])


@dataclass
class Render:
    phase: np.ndarray    # (K,) t/T of each panel in [0, 1)
    time: np.ndarray     # (K,) frame times [s]
    x: np.ndarray        # (NX,) [m]
    surface: np.ndarray  # (K, NX) free-surface height [m]
    nodes: np.ndarray    # (K, N+1, 3) stem centrelines [m]
    bed: float           # z of the stem's base [m]


def render(kelp, run_dir, stem, period, phases=5, x_range=None, points=None):
    """The free surface along x (through the stem's base) and the stem's posture at
    `phases` equally spaced phases of the last whole period of the fluid record."""
    info = fluid_info(run_dir)
    t_end = info.times[-1]
    if t_end - info.times[0] < period * (1 - 1e-9):
        raise PostError(f"the fluid record [{info.times[0]:g}, {t_end:g}] s is shorter than "
                        f"one period of {period:g} s")
    want = t_end - period + period * np.arange(phases) / phases
    frames = [int(np.argmin(np.abs(info.times - t))) for t in want]
    if len(set(frames)) < phases:
        raise PostError(f"{phases} phases need {phases} distinct fluid frames in the last "
                        f"period; the run writes every {np.median(np.diff(info.times)):g} s")
    tf = info.times[frames]
    base = stem.nodes[0, 0]
    length = float(stem.attr("length"))
    if x_range is None:
        x_range = (max(info.x_range[0], base[0] - 4 * length),
                   min(info.x_range[1], base[0] + 4 * length))
    n = points or int(min(801, max(21, round((x_range[1] - x_range[0]) / (0.5 * info.dp)))))
    args = ["--line", f"{x_range[0]:.9g},{base[1]:.9g},{base[2]:.9g}",
            f"{x_range[1]:.9g},{base[1]:.9g},{base[2]:.9g}", n, "--quantity", "elevation",
            "--times", ",".join(f"{v:.12g}" for v in tf)]
    out, keep = run_sample(kelp, run_dir, args, "surface.csv")
    try:
        tab = read_csv(out)
        ts, xs, eta = tab.get("time_s"), tab.get("x_m"), tab.get("surface_z_m")
    finally:
        keep.cleanup()
    x = xs[ts == ts[0]]
    surface = np.array([eta[np.isclose(ts, t)] for t in tf])
    nodes = np.array([stem.nodes[int(np.argmin(np.abs(stem.time - t)))] for t in tf])
    phase = (tf - (t_end - period)) / period
    return Render(phase, tf, x, surface, nodes, float(base[2]))
