"""End-to-end tests of `kelp sweep`: the combinations a product and a zip run, the metrics
against the output files they come from (computed here independently), particles, steps and
repeats of a fluid run, the fluid force of a coupled stem, a killed sweep that
resumes without rerunning finished runs, and bad --vary keys and values that fail before any
run with the --set errors.

Run by ctest with Debian's python3: KELP_BIN and KELP_SOURCE_DIR come from the environment."""
import csv
import itertools
import math
import os
import signal
import subprocess
import tempfile
import time
import unittest

import h5py
import numpy as np

KELP = os.environ["KELP_BIN"]
SRC = os.environ["KELP_SOURCE_DIR"]
STATIC = os.path.join(SRC, "xmlcases", "cantilever_static.xml")
DYNAMIC = os.path.join(SRC, "xmlcases", "cantilever_dynamic.xml")
WAVES = os.path.join(SRC, "xmlcases", "stem_in_waves_morison.xml")

# The reference stem of the cantilever cases (SI units).
E, D, L, Q, RHO = 0.82e6, 0.01, 0.25, 0.002, 290.0
EI = E * math.pi * D**4 / 64


def kelp(*args, timeout=600):
    return subprocess.run([KELP, *args], capture_output=True, text=True, timeout=timeout)


def rows_of(out):
    with open(os.path.join(out, "sweep.csv")) as f:
        return list(csv.DictReader(f))


def table(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def up_crossing_period(t, y):
    """Mean interval between zero up-crossings of y - mean(y) (linear interpolation)."""
    y = y - y.mean()
    tc = [t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
          for i in range(len(y) - 1) if y[i] < 0 <= y[i + 1]]
    return (tc[-1] - tc[0]) / (len(tc) - 1)


def runs_writing_to(out):
    """Pids of the processes whose command line names the directory out."""
    pids = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                if out.encode() in f.read():
                    pids.append(pid)
        except OSError:
            pass
    return pids


class KelpSweep(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def test_product_and_zip_run_the_right_combinations(self):
        out = os.path.join(self.out, "product")
        r = kelp("sweep", STATIC, "--out", out, "--vary", "stem.segments=3,4,6",
                 "--vary", "stem.line_load.q=0.001,0.002", "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        rows = rows_of(out)
        got = [(row["stem.segments"], row["stem.line_load.q"]) for row in rows]
        want = list(itertools.product(["3", "4", "6"], ["0.001", "0.002"]))
        self.assertEqual(got, want)  # every pair once, the last --vary fastest
        dirs = sorted(d for d in os.listdir(out) if os.path.isdir(os.path.join(out, d)))
        self.assertEqual(dirs, sorted(f"stem.segments={n},stem.line_load.q={q}" for n, q in want))
        for n, q in want:
            run_dir = os.path.join(out, f"stem.segments={n},stem.line_load.q={q}")
            with h5py.File(os.path.join(run_dir, "results.h5")) as f:
                self.assertEqual(f["stems/stem"].attrs["segments"], int(n))  # the child got N
            tip = table(os.path.join(run_dir, "stem_tip.csv"))
            # ... and q: the deflection scales with it (linear theory within 1e-2)
            self.assertLess(abs(-(tip["z_m"][-1]) - float(q) * L**4 / (8 * EI)),
                            0.2 * float(q) * L**4 / (8 * EI))
            self.assertTrue(os.path.getsize(os.path.join(run_dir, "run.log")) > 0)
        for row in rows:
            self.assertEqual(row["exit_code"], "0")
            self.assertGreater(float(row["wall_s"]), 0)
            self.assertGreater(float(row["cpu_s"]), 0)
            self.assertGreater(float(row["peak_rss_MiB"]), 1)
            self.assertGreater(float(row["steps"]), 0)

        out = os.path.join(self.out, "zip")
        r = kelp("sweep", STATIC, "--out", out, "--zip", "--vary", "stem.segments=3,4",
                 "--vary", "stem.line_load.q=0.001,0.002", "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual([(x["stem.segments"], x["stem.line_load.q"]) for x in rows_of(out)],
                         [("3", "0.001"), ("4", "0.002")])
        r = kelp("sweep", STATIC, "--out", os.path.join(self.out, "z2"), "--zip",
                 "--vary", "stem.segments=3,4", "--vary", "stem.line_load.q=0.001")
        self.assertEqual(r.returncode, 1)
        self.assertIn("--zip needs lists of one length", r.stderr)

    def test_static_metrics_match_the_tip_csv_and_beam_theory(self):
        out = os.path.join(self.out, "s")
        r = kelp("sweep", STATIC, "--out", out, "--vary", "stem.segments=4,8,16")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("tip_error_rel", r.stdout)  # the closing table
        ref_w = Q * L**4 / (8 * EI)
        finest = table(os.path.join(out, "stem.segments=16", "stem_tip.csv"))
        errors = []
        for row in rows_of(out):
            tip = table(os.path.join(out, f"stem.segments={row['stem.segments']}",
                                     "stem_tip.csv"))
            dz = tip["z_m"][-1] - tip["z_m"][0]
            self.assertAlmostEqual(float(row["tip_dz_m"]), dz, delta=1e-15)
            self.assertAlmostEqual(float(row["tip_deflection_m"]), -dz, delta=1e-15)
            self.assertAlmostEqual(float(row["tip_deflection_ref_m"]), ref_w, delta=1e-15)
            self.assertAlmostEqual(float(row["tip_error_rel"]), abs(-dz - ref_w) / ref_w,
                                   delta=1e-12)
            # static: rmse = |final - final of the finest (last) run|
            self.assertAlmostEqual(float(row["rmse_z_m"]),
                                   abs(tip["z_m"][-1] - finest["z_m"][-1]), delta=1e-15)
            errors.append(float(row["tip_error_rel"]))
        self.assertEqual(float(rows_of(out)[-1]["rmse_z_m"]), 0.0)
        # Hencky chain: O(1/N^2), so the error falls ~4x per doubling
        self.assertGreater(errors[0] / errors[1], 3.0)
        self.assertGreater(errors[1] / errors[2], 3.0)

    def test_dynamic_metrics_match_the_outputs(self):
        # Free vibration: the first-mode period from the tip's up-crossings.
        out = os.path.join(self.out, "d")
        r = kelp("sweep", DYNAMIC, "--out", out, "--vary", "stem.segments=4,6",
                 "--set", "run.end_time=2", "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        omega1 = 1.8751040687 ** 2 * math.sqrt(EI / (RHO * math.pi * D**2 / 4 * L**4))
        fine = table(os.path.join(out, "stem.segments=6", "stem_tip.csv"))
        for row in rows_of(out):
            tip = table(os.path.join(out, f"stem.segments={row['stem.segments']}",
                                     "stem_tip.csv"))
            period = up_crossing_period(tip["time_s"], tip["z_m"])
            self.assertAlmostEqual(float(row["period_s"]), period, delta=1e-9)
            self.assertAlmostEqual(float(row["period_ref_s"]), 2 * math.pi / omega1, delta=1e-9)
            self.assertAlmostEqual(float(row["period_error_rel"]),
                                   abs(period - 2 * math.pi / omega1) / (2 * math.pi / omega1),
                                   delta=1e-9)
            d = tip["z_m"] - np.interp(tip["time_s"], fine["time_s"], fine["z_m"])
            self.assertAlmostEqual(float(row["rmse_z_m"]), math.sqrt(np.mean(d**2)),
                                   delta=1e-12)
            self.assertAlmostEqual(float(row["mae_z_m"]), np.mean(abs(d)), delta=1e-12)

        # Morison stem in waves: sway and fluid force over the last K wave periods, and the
        # RMSE against an explicit --reference (a CSV file).
        out = os.path.join(self.out, "w")
        ref_csv = os.path.join(self.out, "ref.csv")
        with open(ref_csv, "w") as f:
            f.write("time_s,x_m\n0,0\n1,0.01\n3,0.03\n")
        r = kelp("sweep", WAVES, "--out", out, "--vary", "hydrodynamics.ca=0.5,1",
                 "--set", "run.end_time=4.2", "--set", "stem.segments=6", "--periods", "2",
                 "--reference", ref_csv, "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        for row in rows_of(out):
            run_dir = os.path.join(out, f"hydrodynamics.ca={row['hydrodynamics.ca']}")
            tip = table(os.path.join(run_dir, "stem_tip.csv"))
            t0 = tip["time_s"][-1] - 2 * 1.4
            win = tip["time_s"] >= t0 - 1e-12
            self.assertAlmostEqual(float(row["tip_xmax_m"]), tip["x_m"][win].max(), delta=1e-15)
            self.assertAlmostEqual(float(row["tip_xmin_m"]), tip["x_m"][win].min(), delta=1e-15)
            self.assertAlmostEqual(float(row["tip_dx_range_m"]),
                                   np.ptp(tip["x_m"][win]), delta=1e-15)
            with h5py.File(os.path.join(run_dir, "results.h5")) as f:
                t = f["stems/stem/time"][:]
                fx = f["stems/stem/force"][:, :, 0].sum(axis=1)
            w = t >= t0 - 1e-12
            self.assertAlmostEqual(float(row["fx_max_N"]), fx[w].max(), delta=1e-14)
            self.assertAlmostEqual(float(row["fx_min_N"]), fx[w].min(), delta=1e-14)
            inside = tip["time_s"] <= 3
            d = tip["x_m"][inside] - tip["time_s"][inside] * 0.01
            self.assertAlmostEqual(float(row["rmse_x_m"]), math.sqrt(np.mean(d**2)),
                                   delta=1e-12)
        self.assertNotEqual(rows_of(out)[0]["fx_max_N"], rows_of(out)[1]["fx_max_N"])

    def test_fluid_run_particles_steps_and_repeats(self):
        # still_tank2d: gauge p_mid samples every step (plus t = 0), fluid.h5 lists every
        # particle; a scene error (dp 0.02 puts the tank walls outside the domain) is the
        # run's exit code 2 with its message in run.log.
        out = os.path.join(self.out, "f")
        r = kelp("sweep", os.path.join(SRC, "xmlcases", "still_tank2d.xml"), "--out", out,
                 "--vary", "fluid.dp=0.02,0.01", "--set", "run.end_time=0.05", "--threads", "1",
                 "--repeat", "2", "--quiet")
        self.assertEqual(r.returncode, 3, r.stdout + r.stderr)
        bad, good = rows_of(out)
        self.assertEqual(bad["exit_code"], "2")
        with open(os.path.join(out, "fluid.dp=0.02", "run.log")) as f:
            self.assertIn("outside the <domain>", f.read())
        self.assertEqual(good["exit_code"], "0")
        self.assertEqual(good["repeats"], "2")
        self.assertLessEqual(float(good["wall_min_s"]), float(good["wall_s"]))
        run_dir = os.path.join(out, "fluid.dp=0.01")
        with h5py.File(os.path.join(run_dir, "fluid.h5")) as f:
            self.assertEqual(int(good["particles"]), f["fluid/id"].shape[0])
        with open(os.path.join(run_dir, "gauge_p_mid.csv")) as f:
            self.assertEqual(int(good["steps"]), len(f.read().splitlines()) - 2)

    def test_coupled_run_force_comes_from_the_coupling_csv(self):
        # hydrostatic_tank: a stem coupled to the 3D fluid; fx_max_N/fx_min_N are the extremes
        # of Fx_N in <stem>_coupling.csv (no period: over the whole record).
        out = os.path.join(self.out, "c")
        r = kelp("sweep", os.path.join(SRC, "xmlcases", "hydrostatic_tank.xml"), "--out", out,
                 "--vary", "stem.segments=5", "--set", "run.end_time=0.01",
                 "--set", "run.output_interval=0.005", "--threads", "2", "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        (row,) = rows_of(out)
        run_dir = os.path.join(out, "stem.segments=5")
        fx = table(os.path.join(run_dir, "stem_coupling.csv"))["Fx_N"]
        self.assertEqual(float(row["fx_max_N"]), fx.max())
        self.assertEqual(float(row["fx_min_N"]), fx.min())
        with h5py.File(os.path.join(run_dir, "fluid.h5")) as f:
            self.assertEqual(int(row["particles"]), f["fluid/id"].shape[0])

    def test_killed_sweep_resumes_without_rerunning_finished_runs(self):
        out = os.path.join(self.out, "k")
        args = [KELP, "sweep", DYNAMIC, "--out", out, "--vary", "stem.segments=4,5,6,7",
                "--set", "run.end_time=1.5"]
        p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        csv_path = os.path.join(out, "sweep.csv")
        deadline = time.time() + 300
        while time.time() < deadline:
            if os.path.exists(csv_path):
                with open(csv_path) as f:
                    if len(f.read().splitlines()) >= 3:
                        break
            time.sleep(0.05)
        p.send_signal(signal.SIGKILL)
        p.wait()
        time.sleep(0.5)  # the run in flight gets SIGKILL with its parent (PR_SET_PDEATHSIG)
        self.assertEqual(runs_writing_to(out), [])
        finished = rows_of(out)
        self.assertGreaterEqual(len(finished), 2)
        self.assertLess(len(finished), 4, "the sweep finished before it was killed")
        stamps = {row["stem.segments"]: os.stat(os.path.join(
            out, f"stem.segments={row['stem.segments']}", "results.h5")).st_mtime_ns
            for row in finished}
        with open(csv_path, "a") as f:
            f.write("7,0,1,0.")  # a row torn by a kill: dropped on resume
        time.sleep(0.02)
        r = subprocess.run(args, capture_output=True, text=True, timeout=600)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn(f"{len(finished)} already in sweep.csv (skipped)", r.stdout)
        rows = rows_of(out)
        self.assertEqual([row["stem.segments"] for row in rows], ["4", "5", "6", "7"])
        measured = ("exit_code", "wall_s", "cpu_s", "peak_rss_MiB", "steps", "period_s")
        for old, new in zip(finished, rows):  # same rows, same outputs: not run again
            self.assertEqual([old[k] for k in measured], [new[k] for k in measured])
            n = old["stem.segments"]
            self.assertEqual(os.stat(os.path.join(out, f"stem.segments={n}",
                                                  "results.h5")).st_mtime_ns, stamps[n])
        # all complete now: a third call runs nothing
        r = subprocess.run(args, capture_output=True, text=True, timeout=600)
        self.assertIn("4 already in sweep.csv (skipped)", r.stdout)
        self.assertNotIn("running", r.stdout)

    def test_bad_vary_fails_before_any_run_with_the_set_error(self):
        for key_value, vary in [("stem.segmentz=5", "stem.segmentz=5,6"),
                                ("stem.segments=abc", "stem.segments=4,abc"),
                                ("solver.rtol=-1", "solver.rtol=1e-6,-1"),
                                ("nosuch.thing=1", "nosuch.thing=1")]:
            out = os.path.join(self.out, "bad")
            r = kelp("sweep", STATIC, "--out", out, "--vary", vary)
            check = kelp("check", STATIC, "--set", key_value)
            self.assertEqual(check.returncode, 2)
            self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
            set_error = check.stderr.strip().split("error: ", 1)[1]
            self.assertIn(set_error, r.stderr)
            self.assertFalse(os.path.exists(out), "a run started before the values were checked")
        r = kelp("sweep", STATIC, "--out", os.path.join(self.out, "b2"), "--vary", "stem.segments")
        self.assertEqual(r.returncode, 1)
        self.assertIn("--vary needs KEY=V1,V2", r.stderr)
        r = kelp("sweep", STATIC, "--out", os.path.join(self.out, "b2"), "--vary",
                 "stem.segments=4,5,4")
        self.assertEqual(r.returncode, 1)
        self.assertIn("the value '4' is given twice", r.stderr)
        r = kelp("sweep", STATIC, "--out", os.path.join(self.out, "b3"), "--vary",
                 "stem.segments=4", "--metric", "period_of_nothing")
        self.assertEqual(r.returncode, 1)
        self.assertIn("unknown", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.out, "b3")))


if __name__ == "__main__":
    unittest.main()
