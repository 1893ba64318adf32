"""Synthetic fluid.h5 files in kelp's layout (docs/OUTPUT.md) with fields of known value, for
the tests of `kelp sample`: particles on a regular lattice of spacing dp (cell centres of a
box), cut at a free surface, with velocity and pressure set from given functions and the
density from the Tait EOS of that pressure."""
import h5py
import numpy as np

RHO0, GAMMA, G = 1000.0, 7.0, 9.81


def lattice(dp, lo, hi, dim):
    """Cell centres of the box [lo, hi] (3 values each; 2D uses x and z) on spacing dp."""
    axes = [0, 2] if dim == 2 else [0, 1, 2]
    grids = [np.arange(lo[a] + 0.5 * dp, hi[a] - 0.49 * dp, dp) for a in axes]
    mesh = np.meshgrid(*grids, indexing="ij")
    pts = np.zeros((mesh[0].size, 3))
    for a, m in zip(axes, mesh):
        pts[:, a] = m.ravel()
    return pts


def write_fluid_h5(path, dim, dp, pos, vel, pressure, times=(0.0,), kernel="Wendland",
                   coefh=1.0, c0=20.0, boundary=None):
    """Writes `path` with len(times) identical frames of the fluid particles (pos, vel:
    (N, 3); pressure: (N,)) and optional boundary positions (kind 1, at rest)."""
    h = coefh * np.sqrt(dim) * dp
    b = c0 * c0 * RHO0 / GAMMA
    rho = RHO0 * (1.0 + pressure / b) ** (1.0 / GAMMA)
    kind = np.zeros(len(pos), dtype=np.uint8)
    if boundary is not None and len(boundary):
        pos = np.vstack([pos, boundary])
        vel = np.vstack([vel, np.zeros_like(boundary)])
        rho = np.concatenate([rho, np.full(len(boundary), RHO0)])
        pressure = np.concatenate([pressure, np.zeros(len(boundary))])
        kind = np.concatenate([kind, np.ones(len(boundary), dtype=np.uint8)])
    n, f_count = len(pos), len(times)
    with h5py.File(path, "w") as f:
        f.attrs["case_name"] = "synthetic"
        f.attrs["status"] = "completed"
        f.attrs["dimension"] = np.int32(dim)
        for key, value in (("dp", dp), ("h", h), ("c0", c0), ("rho0", RHO0), ("gamma", GAMMA)):
            f.attrs[key] = float(value)
        f.attrs["kernel"] = kernel
        g = f.create_group("fluid")
        g["time"] = np.asarray(times, dtype=float)
        g["kind"] = kind
        g["id"] = np.arange(n, dtype=np.int64)
        g["position"] = np.repeat(pos[None].astype(np.float32), f_count, axis=0)
        g["velocity"] = np.repeat(vel[None].astype(np.float32), f_count, axis=0)
        g["density"] = np.repeat(rho[None].astype(np.float32), f_count, axis=0)
        g["pressure"] = np.repeat(pressure[None].astype(np.float32), f_count, axis=0)
