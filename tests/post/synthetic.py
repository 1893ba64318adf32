"""Synthetic kelp run output for the kelp-post tests, in exactly the layout the C++
writer produces (docs/POSTPROCESSING.md, "Inputs"): a cantilever along +z swaying in x
as w(s, t) = A phi1(s) sin(omega t), phi1 the clamped-free first mode normalised to 1
at the tip, with a uniform line force f0 cos(omega t) in x."""

import math
import os
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
TOOLS = HERE.parent.parent / "tools"
KELP_POST = TOOLS / "kelp-post"
for _path in (TOOLS, HERE.parent / "tools"):  # kelp_post; tests/tools/synthetic_fluid.py
    if str(_path) not in sys.path:
        sys.path.insert(0, str(_path))

BETA1_L = 1.8751040687119611  # first root of cos(x) cosh(x) = -1


def phi1(s, length):
    """Clamped-free first bending mode, phi1(0) = 0, phi1(L) = 1."""
    b = BETA1_L / length
    sigma = ((math.cosh(BETA1_L) + math.cos(BETA1_L))
             / (math.sinh(BETA1_L) + math.sin(BETA1_L)))

    def raw(x):
        return np.cosh(b * x) - np.cos(b * x) - sigma * (np.sinh(b * x) - np.sin(b * x))
    return raw(np.asarray(s, dtype=float)) / raw(length)


def make_run(run_dir, stem="stem", amplitude=0.02, freq=1.0, segments=20, length=0.25,
             diameter=0.01, youngs_modulus=0.82e6, density=290.0, end_time=4.0, dt=0.01,
             f0=0.5, case_name="synthetic_cantilever", extra_stems=()):
    """Write run_dir/results.h5 and run_dir/<stem>_tip.csv; returns the time vector."""
    import h5py
    run_dir = Path(run_dir)
    os.makedirs(run_dir, exist_ok=True)
    t = dt * np.arange(int(round(end_time / dt)) + 1)
    w = 2 * math.pi * freq
    with h5py.File(run_dir / "results.h5", "w") as f:
        f.attrs["case_name"] = case_name
        f.attrs["kelp_version"] = "0.1.0"
        f.attrs["status"] = "completed"
        for name in (stem,) + tuple(extra_stems):
            n = segments
            s = np.linspace(0.0, length, n + 1)
            shape = phi1(s, length)
            nodes = np.zeros((t.size, n + 1, 3))
            nodes[:, :, 0] = amplitude * np.outer(np.sin(w * t), shape)
            nodes[:, :, 2] = s
            pos = 0.5 * (nodes[:, 1:] + nodes[:, :-1])
            d = nodes[:, 1:] - nodes[:, :-1]
            theta = np.arctan2(d[:, :, 0], d[:, :, 2])
            quat = np.zeros((t.size, n, 4))
            quat[:, :, 0] = np.cos(theta / 2)
            quat[:, :, 2] = np.sin(theta / 2)
            vel = np.zeros_like(pos)
            vel[:, :, 0] = amplitude * w * np.outer(np.cos(w * t), 0.5 * (shape[1:] + shape[:-1]))
            omega = np.zeros_like(pos)
            omega[:, :, 1] = np.gradient(theta, t, axis=0)
            force = np.zeros_like(pos)
            force[:, :, 0] = (f0 * length / n) * np.cos(w * t)[:, None]
            g = f.create_group(f"stems/{name}")
            g.attrs["segments"] = n
            g.attrs["length"] = length
            g.attrs["diameter"] = diameter
            g.attrs["youngs_modulus"] = youngs_modulus
            g.attrs["density"] = density
            for key, arr in (("time", t), ("nodes", nodes), ("position", pos),
                             ("quaternion", quat), ("velocity", vel),
                             ("angular_velocity", omega), ("force", force),
                             ("torque", np.zeros_like(pos))):
                g.create_dataset(key, data=arr.astype(np.float64))
            tip = nodes[:, -1, :]
            vtip = np.zeros_like(tip)
            vtip[:, 0] = amplitude * w * np.cos(w * t)
            np.savetxt(run_dir / f"{name}_tip.csv", np.column_stack([t, tip, vtip]),
                       delimiter=",", header="time_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s",
                       comments="", fmt="%.12g")
    return t


def write_csv(path, columns):
    """CSV from an ordered dict name -> 1-D array."""
    names = list(columns)
    np.savetxt(path, np.column_stack([columns[k] for k in names]), delimiter=",",
               header=",".join(names), comments="", fmt="%.12g")
    return Path(path)


CASE_XML = """<kelp name="cantilever_dynamic">
  <gravity acceleration="0 0 -9.81"/>
  <stem name="stem" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5" density="290" segments="20" joints="hencky" base="0 0 0" direction="0 0 1"/>
  <run mode="dynamic" end_time="4.3" output_interval="0.005"/>
</kelp>
"""


def make_wave_run(run_dir, dp=0.01, period=1.4, depth=0.35, wave_amplitude=0.03,
                  stem_amplitude=0.02, periods=1.5, frames_per_period=20, circulation=0.02,
                  core=0.04, x_range=(-0.6, 0.6)):
    """A coupled run's output without running one: the cantilever of make_run (base at the
    origin, swaying in x with the wave period) in a 2D fluid.h5 under a linear wave
    eta = a cos(kx - wt) with its orbital velocity, plus a Lamb-Oseen vortex of circulation
    Gamma and core radius rc centred on the tip (peak vorticity Gamma / (pi rc^2)). The
    particles stand in columns dp apart, each column split into equal cells up to the
    surface (volumes set through the density); gauges gauge_eta_stem.csv and
    gauge_u_stem_z0175.csv at x = 0. Returns (times, the peak vorticity)."""
    from synthetic_fluid import RHO0, G, write_fluid_h5
    from kelp_post import stokes
    t = make_run(run_dir, amplitude=stem_amplitude, freq=1.0 / period,
                 end_time=periods * period, dt=period / frames_per_period,
                 case_name="synthetic_stem_in_waves")
    import h5py
    with h5py.File(Path(run_dir) / "results.h5", "r") as f:
        tips = f["stems/stem/nodes"][:, -1, :]
    k = stokes.wavenumber(period, depth)
    w = 2 * math.pi / period
    xc = np.arange(x_range[0] + 0.5 * dp, x_range[1] - 0.49 * dp, dp)
    nz = int(round(depth / dp))
    x = np.repeat(xc, nz)
    frac = np.tile((np.arange(nz) + 0.5) / nz, xc.size)
    pos, vel, press, rho = [], [], [], []
    for n, tn in enumerate(t):
        th = k * x - w * tn
        surf = depth + wave_amplitude * np.cos(th)
        z = frac * surf
        u = wave_amplitude * w * np.cosh(k * z) / np.sinh(k * depth) * np.cos(th)
        v = wave_amplitude * w * np.sinh(k * z) / np.sinh(k * depth) * np.sin(th)
        rx, rz = x - tips[n, 0], z - tips[n, 2]
        r2 = rx * rx + rz * rz + 1e-30
        ut = circulation / (2 * math.pi) * (1 - np.exp(-r2 / core ** 2)) / r2  # u_theta / r
        # omega_y = du/dz - dw/dx > 0 for (u, w) = ut (rz, -rx).
        u, v = u + ut * rz, v - ut * rx
        pos.append(np.stack([x, 0 * x, z], axis=1))
        vel.append(np.stack([u, 0 * u, v], axis=1))
        press.append(RHO0 * G * (surf - z))
        rho.append(RHO0 * dp / (surf / nz))  # volume dp x (surf / nz)
    write_fluid_h5(Path(run_dir) / "fluid.h5", 2, dp, np.array(pos), np.array(vel),
                   np.array(press), times=t, density=np.array(rho))
    # Gauges at the stem (x = 0) as a fluid run writes them: the linear wave's surface and
    # its u at z = 0.175 m, every 0.01 s.
    tg = np.arange(0.0, t[-1] + 1e-9, 0.01)
    write_csv(Path(run_dir) / "gauge_eta_stem.csv",
              {"time_s": tg, "surface_z_m": depth + wave_amplitude * np.cos(w * tg)})
    write_csv(Path(run_dir) / "gauge_u_stem_z0175.csv", {
        "time_s": tg, "vx_m_s": wave_amplitude * w * math.cosh(k * 0.175)
        / math.sinh(k * depth) * np.cos(w * tg)})
    return t, circulation / (math.pi * core ** 2)


if __name__ == "__main__":
    # /usr/bin/python3 tests/post/synthetic.py DIR: the synthetic stem-in-waves run in DIR
    # (the run of tests/post/test_field_plots.py, for trying the field figures).
    if len(sys.argv) != 2:
        sys.exit("usage: synthetic.py DIR")
    times, peak = make_wave_run(sys.argv[1])
    print(f"wrote {sys.argv[1]}: {times.size} frames, vortex peak {peak:.4g} 1/s")
