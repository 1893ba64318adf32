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
                   coefh=1.0, c0=20.0, density=None):
    """Writes `path` with the fluid particles (pos, vel: (N, 3), pressure: (N,), the same in
    every one of len(times) frames; or (F, N, 3) and (F, N): one per frame). The density is
    the Tait EOS of the pressure unless given (the sampler takes the volumes rho0 dp^D / rho
    from it)."""
    h = coefh * np.sqrt(dim) * dp
    b = c0 * c0 * RHO0 / GAMMA
    pos, vel, pressure = (np.asarray(a, dtype=float) for a in (pos, vel, pressure))
    rho = RHO0 * (1.0 + pressure / b) ** (1.0 / GAMMA) if density is None else np.asarray(density)
    f_count = len(times)
    if pos.ndim == 2:
        pos, vel, pressure, rho = (np.repeat(a[None], f_count, axis=0)
                                   for a in (pos, vel, pressure, rho))
    n = pos.shape[1]
    with h5py.File(path, "w") as f:
        f.attrs["case_name"] = "synthetic"
        f.attrs["status"] = "completed"
        f.attrs["dimension"] = np.int32(dim)
        for key, value in (("dp", dp), ("h", h), ("c0", c0), ("rho0", RHO0), ("gamma", GAMMA)):
            f.attrs[key] = float(value)
        f.attrs["kernel"] = kernel
        g = f.create_group("fluid")
        g["time"] = np.asarray(times, dtype=float)
        g["kind"] = np.zeros(n, dtype=np.uint8)
        g["id"] = np.arange(n, dtype=np.int64)
        g["position"] = pos.astype(np.float32)
        g["velocity"] = vel.astype(np.float32)
        g["density"] = rho.astype(np.float32)
        g["pressure"] = pressure.astype(np.float32)
