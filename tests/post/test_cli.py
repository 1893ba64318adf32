"""kelp-post command line: every plot subcommand on a synthetic run, and user errors
(missing/malformed file, missing column) -> exit 2, one line naming it, no traceback."""

import math
import os
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np

import synthetic

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def kelp_post(*args):
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1")
    return subprocess.run([sys.executable, str(synthetic.KELP_POST), *map(str, args)],
                          capture_output=True, text=True, env=env, timeout=120)


class CliTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.root = Path(cls.tmp.name)
        cls.run_dir = cls.root / "run"
        t = synthetic.make_run(cls.run_dir, amplitude=0.02, freq=1.0, end_time=6.0)
        cls.gauge = synthetic.write_csv(cls.run_dir / "gauge_g1.csv", {
            "time_s": t, "eta_m": 0.01 * np.sin(2 * math.pi * t),
            "u_m_s": 0.1 * np.sin(2 * math.pi * t)})
        cls.ref = synthetic.write_csv(cls.root / "ref.csv", {
            "time_s": t, "dx_m": 0.018 * np.sin(2 * math.pi * t), "x_m": 0.018 * np.sin(2 * math.pi * t),
            "z_m": np.full(t.size, 0.249)})
        cls.case = cls.root / "case.xml"
        cls.case.write_text(synthetic.CASE_XML)
        cls.conv = synthetic.write_csv(cls.root / "conv.csv", {
            "segments": np.array([5.0, 10, 20, 40]),
            "error_m": 2.0 * np.array([5.0, 10, 20, 40]) ** -2})

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def ok(self, *args):
        r = kelp_post(*args)
        self.assertEqual(r.returncode, 0, f"kelp-post {' '.join(map(str, args))}\n{r.stderr}")
        return r

    def assertPng(self, path):
        path = Path(path)
        self.assertTrue(path.is_file(), f"{path} not written")
        data = path.read_bytes()
        self.assertTrue(data.startswith(PNG_MAGIC), f"{path} is not a PNG")
        self.assertGreater(len(data), 2000, f"{path} is (nearly) empty")

    def fail_with(self, args, *needles):
        r = kelp_post(*args)
        self.assertEqual(r.returncode, 2, f"{args}: rc {r.returncode}\n{r.stderr}")
        self.assertNotIn("Traceback", r.stderr)
        last = r.stderr.strip().splitlines()[-1]
        self.assertTrue(last.startswith("kelp-post: error:"), last)
        for n in needles:
            self.assertIn(str(n), last)
        return last

    # ---------------------------------------------------------------- smoke tests
    def test_posture(self):
        out = self.root / "o_posture"
        self.ok("posture", self.run_dir, "--period", 1.0, "--count", 10,
                "--reference-tips", self.ref, "--out", out, "--pdf")
        self.assertPng(out / "posture_stem.png")
        self.assertTrue((out / "posture_stem.pdf").stat().st_size > 0)
        self.ok("posture", self.run_dir, "--t0", 1, "--t1", 2)  # default out: the run dir
        self.assertPng(self.run_dir / "posture_stem.png")

    def test_series(self):
        out = self.root / "o_series"
        self.ok("series", self.run_dir, "--stem", "stem", "--reference", self.ref, "--out", out)
        self.assertPng(out / "series_stem.png")

    def test_spectrum(self):
        out = self.root / "o_spectrum"
        r = self.ok("spectrum", self.run_dir, "--column", "tip_dx_m", "--period", 1.0,
                    "--out", out)
        self.assertPng(out / "spectrum_tip_dx_m.png")
        first = r.stdout.splitlines()[2].split()  # rank, f, amplitude of the top peak
        self.assertAlmostEqual(float(first[1]), 1.0, places=6)
        self.assertAlmostEqual(float(first[2]), 0.02, delta=0.0002)
        self.ok("spectrum", self.gauge, "--column", "eta_m", "--window", "hann", "--out", out)
        self.assertPng(out / "spectrum_eta_m.png")

    def test_phase(self):
        out = self.root / "o_phase"
        self.ok("phase", self.run_dir, "--column", "force_x_N", "--crossings", "u_m_s",
                "--out", out)
        self.assertPng(out / "phase_force_x_N.png")
        self.ok("phase", self.run_dir / "stem_tip.csv", "--column", "x_m", "--period", 1.0,
                "--spread", "minmax", "--out", out)
        self.assertPng(out / "phase_x_m.png")

    def test_cycles(self):
        out = self.root / "o_cycles"
        r = self.ok("cycles", self.run_dir / "stem_tip.csv", "--column", "x_m", "--column",
                    "z_m", "--period", 1.0, "--out", out)
        self.assertIn("x_m:", r.stdout)
        self.assertIn("| cycle | t [s] | max | min | range | mean | rms |", r.stdout)
        rows = (out / "cycles.csv").read_text().splitlines()
        self.assertEqual(rows[0], "column,cycle,start_s,end_s,max,min,range,mean,rms")
        self.assertGreater(len(rows), 2)

    def test_compare(self):
        out = self.root / "o_compare"
        r = self.ok("compare", self.run_dir, self.ref, "--column", "tip_dx_m",
                    "--ref-column", "dx_m", "--align", "xcorr", "--max-shift", 0.4,
                    "--out", out)
        self.assertPng(out / "compare_tip_dx_m.png")
        rows = dict(line.split(",") for line in
                    (out / "metrics.csv").read_text().splitlines()[1:])
        # tip 0.02 sin vs 0.018 sin: RMSE 0.002/sqrt(2) (6 whole periods + one sample)
        self.assertAlmostEqual(float(rows["rmse"]), 0.002 / math.sqrt(2), delta=2e-5)
        self.assertAlmostEqual(float(rows["shift_s"]), 0.0, delta=1e-6)
        self.assertIn("| rmse |", (out / "metrics.md").read_text())
        self.assertIn("| rmse |", r.stdout)

    def test_numbers(self):
        r = self.ok("numbers", self.case, "--velocity", 0.1, "--period", 2.0)
        self.assertIn("| Ca |", r.stdout)
        self.assertIn("3.88183", r.stdout)
        r = self.ok("numbers", self.case, "--velocity-from", self.gauge, "--column", "u_m_s")
        self.assertIn("U_w = 0.1 m/s", r.stdout)
        out = self.root / "o_numbers"
        self.ok("numbers", self.case, "--velocity", 0.1, "--period", 2.0,
                "--length-scale", "submerged", "--water-depth", 0.2, "--out", out)
        self.assertIn("| l | input | 0.2 | m |", (out / "numbers.md").read_text())

    def test_numbers_of_a_fluid_case(self):
        # The coupled stem in waves: depth from <fluid h_swl="0.35">, density from rho0, so the
        # submerged length is the whole stem (0.25 m < 0.35 m) without --water-depth.
        case = Path(__file__).resolve().parents[2] / "xmlcases" / "stem_in_waves.xml"
        out = self.root / "o_numbers_fluid"
        self.ok("numbers", case, "--velocity", 0.1, "--period", 1.4, "--length-scale",
                "submerged", "--out", out)
        self.assertIn("| l | input | 0.25 | m |", (out / "numbers.md").read_text())

    def test_convergence(self):
        out = self.root / "o_conv"
        r = self.ok("convergence", self.conv, "--x", "segments", "--y", "error_m", "--out", out)
        self.assertIn("fitted order p = 2.00", r.stdout)
        self.assertPng(out / "convergence_error_m.png")

    # ---------------------------------------------------------------- user errors
    def test_missing_run(self):
        missing = self.root / "no_such_run"
        self.fail_with(["posture", missing], missing)
        self.fail_with(["spectrum", missing, "--column", "x_m"], missing)

    def test_missing_results_h5(self):
        empty = self.root / "empty_run"
        empty.mkdir(exist_ok=True)
        self.fail_with(["series", empty], "results.h5")

    def test_malformed_files(self):
        bad = self.root / "bad_run"
        bad.mkdir(exist_ok=True)
        (bad / "results.h5").write_text("this is not HDF5\n")
        self.fail_with(["posture", bad], "results.h5")
        csv = self.root / "bad.csv"
        csv.write_text("time_s,eta_m\n0.0,abc\n")
        self.fail_with(["spectrum", csv, "--column", "eta_m"], "bad.csv")
        xml = self.root / "bad.xml"
        xml.write_text("<kelp><stem")
        self.fail_with(["numbers", xml, "--velocity", 0.1, "--period", 2], "bad.xml")

    def test_missing_column(self):
        self.fail_with(["spectrum", self.gauge, "--column", "nope_m"], "nope_m")
        self.fail_with(["phase", self.run_dir, "--column", "eta_m", "--crossings", "zzz"], "zzz")
        self.fail_with(["compare", self.run_dir, self.ref, "--column", "tip_dz_m"], "tip_dz_m")
        self.fail_with(["convergence", self.conv, "--x", "dp", "--y", "error_m"], "dp")
        self.fail_with(["posture", self.run_dir, "--reference-tips", self.gauge], "x_m")

    def test_missing_dataset_and_stem(self):
        import h5py
        d = self.root / "noforce_run"
        synthetic.make_run(d, end_time=1.0)
        with h5py.File(d / "results.h5", "a") as f:
            del f["stems/stem/force"]
        self.fail_with(["series", d], "force")
        self.fail_with(["posture", self.run_dir, "--stem", "kelp9"], "kelp9")

    def test_bad_option(self):
        r = kelp_post("spectrum", self.gauge, "--column", "eta_m", "--period", "-1")
        self.assertEqual(r.returncode, 2)
        self.assertNotIn("Traceback", r.stderr)


if __name__ == "__main__":
    unittest.main()
