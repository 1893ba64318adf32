"""Generated canopies end to end (docs/CANOPY.md, "Generated canopies"): the shipped 2 x 2
canopy of Morison stems in a current (xmlcases/canopy_morison_current.xml) bends every stem
exactly as the same stem alone (an independent run of one <stem>); its canopy0.csv holds every
stem's base and tip at every output time, equal to the per-stem tip CSVs; `kelp info` lists
the canopy; a canopy killed after a checkpoint resumes its table without lost or repeated rows;
a random canopy denser than fits is refused at once (exit 2); a canopy of coupled Morison
stems in a 3D fluid writes its table too.

Run by ctest with Debian's python3: KELP_BIN and KELP_SOURCE_DIR come from the environment."""
import os
import subprocess
import tempfile
import time
import unittest

import h5py
import numpy as np

KELP = os.environ["KELP_BIN"]
SRC = os.environ["KELP_SOURCE_DIR"]
CASE = os.path.join(SRC, "xmlcases", "canopy_morison_current.xml")
STEMS = ["canopy0_000", "canopy0_001", "canopy0_002", "canopy0_003"]

# The canopy's template as one explicit stem at the origin, in the same run and flow.
SINGLE = """<kelp name="single">
  <gravity acceleration="0 0 -9.81"/>
  <solver rtol="1e-8" atol="1e-10"/>
  <run mode="static" end_time="30" output_interval="0.1" tolerance="1e-7"/>
  <stem name="alone" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="20" joints="hencky" base="0 0 0" direction="0 0 1"/>
  <hydrodynamics model="morison" fluid_density="1000" drag="constant" cd="1.95" cf="0" ca="1">
    <current depth="0.5" speed="0.1" direction="1 0 0" profile="uniform"/>
  </hydrodynamics>
</kelp>
"""

# A canopy of two sub-resolution Morison stems in a periodic channel current (from
# xmlcases/morison_stem_channel.xml), a few steps.
COUPLED = """<kelp name="coupled_canopy">
  <gravity acceleration="0 0 -9.81"/>
  <solver rtol="1e-4" atol="1e-9"/>
  <run mode="dynamic" end_time="0.004" output_interval="0.002"/>
  <canopy name="row" lo="-0.04 -0.01" hi="0.04 0.01" spacing="0.04" arrangement="aligned">
    <stem length="0.08" diameter="0.004" youngs_modulus="1e9" poisson_ratio="0.5"
          density="1000" segments="8" base="0 0 0" direction="0 0 1">
      <coupling model="morison" drag="constant" cd="1.2" ca="1"/>
    </stem>
  </canopy>
  <fluid dimension="3" dp="0.01" coefsound="10">
    <domain lo="-0.06 -0.06 -0.04" hi="0.06 0.06 0.2" periodic="xy"/>
    <fluid_box name="water" lo="-0.06 -0.06 0" hi="0.06 0.06 0.12" velocity="0.1 0 0"/>
    <tank name="channel" lo="-0.06 -0.06 0" hi="0.06 0.06 0.16" layers="3"/>
  </fluid>
</kelp>
"""

# The shipped canopy in a dynamic run long enough to be killed after a checkpoint.
DYNAMIC = open(CASE).read().replace(
    '<run mode="static" end_time="30" output_interval="0.1" tolerance="1e-7"/>',
    '<run mode="dynamic" end_time="0.6" output_interval="0.01" checkpoint_interval="0.15"/>')
DYNAMIC_SETS = ["--set", "canopy.stem.segments=8", "--set", "solver.rtol=1e-6", "--set",
                "solver.atol=1e-9"]


def run(*args, timeout=300):
    return subprocess.run([KELP, *args], capture_output=True, text=True, timeout=timeout,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))


def table(path):
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


class Canopy(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = cls.tmp.name
        cls.out = os.path.join(cls.dir, "canopy")
        r = run("run", CASE, "--out", cls.out, "--quiet")
        assert r.returncode == 0, r.stdout + r.stderr
        single = os.path.join(cls.dir, "single.xml")
        with open(single, "w") as f:
            f.write(SINGLE)
        cls.single = os.path.join(cls.dir, "single")
        r = run("run", single, "--out", cls.single, "--quiet")
        assert r.returncode == 0, r.stdout + r.stderr

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def write(self, name, text):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_every_stem_bends_as_the_same_stem_alone(self):
        alone = table(os.path.join(self.single, "alone_tip.csv"))[-1]
        with h5py.File(os.path.join(self.out, "results.h5"), "r") as f:
            self.assertEqual(f.attrs["status"], "completed")
            self.assertEqual(sorted(f["stems"]), STEMS)
            bases = {s: f["stems"][s]["nodes"][0, 0, :] for s in STEMS}
        deflection = alone[1] - 0.0
        self.assertGreater(deflection, 0.02)  # the current bends it ~3 cm
        expected_bases = {"canopy0_000": (0.05, 0.05), "canopy0_001": (0.15, 0.05),
                          "canopy0_002": (0.05, 0.15), "canopy0_003": (0.15, 0.15)}
        for s in STEMS:
            np.testing.assert_allclose(bases[s][:2], expected_bases[s], rtol=0, atol=1e-15)
            tip = table(os.path.join(self.out, s + "_tip.csv"))[-1]
            # The static tip displacement from the base equals the single stem's (the relaxation
            # converges to 1e-7 of L; the same equations but for the base's rounding).
            np.testing.assert_allclose(tip[1:4] - [bases[s][0], bases[s][1], 0.0], alone[1:4],
                                       rtol=0, atol=1e-8, err_msg=s)

    def test_the_canopy_table_holds_every_stems_base_and_tip(self):
        rows = table(os.path.join(self.out, "canopy0.csv"))
        with open(os.path.join(self.out, "canopy0.csv")) as f:
            self.assertEqual(f.readline().strip(),
                             "time_s,stem,base_x_m,base_y_m,base_z_m,tip_x_m,tip_y_m,tip_z_m")
        with h5py.File(os.path.join(self.out, "results.h5"), "r") as f:
            for k, s in enumerate(STEMS):
                mine = rows[rows[:, 1] == k]
                tips = table(os.path.join(self.out, s + "_tip.csv"))
                self.assertEqual(len(mine), len(tips))
                np.testing.assert_array_equal(mine[:, 0], tips[:, 0])
                np.testing.assert_array_equal(mine[:, 5:8], tips[:, 1:4])
                np.testing.assert_array_equal(mine[:, 2:5], f["stems"][s]["nodes"][:, 0, :])
        # One row per stem per output time, the stems in order within each time.
        self.assertEqual(len(rows) % 4, 0)
        np.testing.assert_array_equal(rows[:, 1], np.tile(np.arange(4), len(rows) // 4))

    def test_info_lists_the_canopy(self):
        r = run("info", CASE)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("4 stem(s), no fluid scene", r.stdout)
        self.assertIn("<canopy name=\"canopy0\"> line 20: 4 stems canopy0_000 .. canopy0_003, "
                      "aligned, spacing 0.1 m, region x 0 .. 0.2 m, y 0 .. 0.2 m (0.04 m^2)",
                      r.stdout)
        self.assertIn("density asked 100 1/m^2, realised 100 1/m^2 -> canopy0.csv", r.stdout)
        r = run("info", CASE, "--set", "canopy.arrangement=random", "--set",
                "canopy.spacing=0.05", "--set", "canopy.seed=4")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("16 stems canopy0_000 .. canopy0_015, random, spacing 0.05 m, seed 4, "
                      "min_gap 0 m", r.stdout)
        self.assertIn("density asked 400 1/m^2, realised 400 1/m^2", r.stdout)

    def test_a_random_canopy_denser_than_fits_is_refused_at_once(self):
        start = time.monotonic()
        r = run("check", CASE, "--set", "canopy.arrangement=random", "--set",
                "canopy.spacing=0.0123", "--set", "canopy.min_gap=0.002")
        self.assertLess(time.monotonic() - start, 20)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("canopy_morison_current.xml:20: <canopy name=\"canopy0\">: arrangement "
                      "'random' placed ", r.stderr)
        self.assertIn("of the 264 stems asked (attribute 'spacing' = '0.0123' m", r.stderr)

    def test_a_killed_canopy_resumes_its_table(self):
        self.assertIn('checkpoint_interval="0.15"', DYNAMIC)
        case = self.write("dynamic.xml", DYNAMIC)
        sets = DYNAMIC_SETS
        full = os.path.join(self.dir, "full")
        r = run("run", case, "--out", full, "--quiet", *sets)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        out = os.path.join(self.dir, "killed")
        p = subprocess.Popen([KELP, "run", case, "--out", out, "--quiet", *sets],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 120
        while not os.path.exists(os.path.join(out, "checkpoint.h5")):
            if p.poll() is not None or time.monotonic() > deadline:
                break
            time.sleep(0.005)
        p.kill()
        p.communicate()
        if p.returncode == 0:  # finished before it could be killed: nothing to resume
            self.skipTest("the run ended before its first checkpoint was seen")
        r = run("run", case, "--out", out, "--quiet", "--resume", *sets)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        a = table(os.path.join(full, "canopy0.csv"))
        b = table(os.path.join(out, "canopy0.csv"))
        self.assertEqual(a.shape, b.shape)
        np.testing.assert_array_equal(a[:, :2], b[:, :2])
        # Within the integrator's tolerances (rtol 1e-6, atol 1e-9; amplitude ~ 0.25 m).
        np.testing.assert_allclose(b[:, 2:], a[:, 2:], rtol=0, atol=10 * (1e-9 + 1e-6 * 0.25))
        for k, s in enumerate(STEMS):
            tips = table(os.path.join(out, s + "_tip.csv"))
            np.testing.assert_array_equal(b[b[:, 1] == k][:, 5:8], tips[:, 1:4])

    def test_a_canopy_of_coupled_morison_stems_in_a_fluid(self):
        case = self.write("coupled.xml", COUPLED)
        out = os.path.join(self.dir, "coupled")
        r = run("run", case, "--out", out, "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        rows = table(os.path.join(out, "row.csv"))
        self.assertEqual(len(rows), 2 * 3)  # two stems at t = 0, 0.002, 0.004
        np.testing.assert_allclose(rows[:2, 2], [-0.02, 0.02], rtol=0, atol=1e-15)
        for k, s in enumerate(["row_000", "row_001"]):
            self.assertTrue(os.path.exists(os.path.join(out, s + "_coupling.csv")))
            tips = table(os.path.join(out, s + "_tip.csv"))
            np.testing.assert_array_equal(rows[rows[:, 1] == k][:, 5:8], tips[:, 1:4])
        r = run("info", case)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("<canopy name=\"row\"> line 5: 2 stems row_000 .. row_001", r.stdout)


if __name__ == "__main__":
    unittest.main()
