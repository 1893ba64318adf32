"""Checkpoint and resume end to end (docs/OUTPUT.md, "Checkpoint"): a small coupled stem tank
with deterministic="true" killed by SIGKILL at a random step after a checkpoint, or stopped by
SIGTERM, then resumed with --resume, gives output bitwise identical to the uninterrupted run's
(every dataset and attribute of fluid.h5 and results.h5, every CSV byte for byte); a stem-only
case resumed agrees within its integrator's tolerances; fluid removed by outflow="remove"
resumes bitwise; --resume refuses a missing, foreign, truncated or damaged checkpoint with the
file and the reason, leaving the output untouched.

Run by ctest with Debian's python3: KELP_BIN and KELP_SOURCE_DIR come from the environment."""
import os
import random
import shlex
import signal
import subprocess
import tempfile
import time
import unittest

import h5py
import numpy as np

KELP = os.environ["KELP_BIN"]
SRC = os.environ["KELP_SOURCE_DIR"]
CANTILEVER = os.path.join(SRC, "xmlcases", "cantilever_dynamic.xml")

# A tilted stem in a small 3D tank of still water (about 3800 particles, 140 steps, a few
# seconds): buoyancy moves it, so the chain, the coupling's accumulators and guards, the gauge
# and every output file change at every step.
TANK = """<kelp name="ckpt_tank">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="0.03" output_interval="0.005" checkpoint_interval="0.004"/>
  <stem name="s1" length="0.2" diameter="0.02" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="5" base="0 0 0" direction="0.3 0 1">
    <coupling envelope="0.04"/>
  </stem>
  <fluid dimension="3" dp="0.02" deterministic="true">
    <domain lo="-0.2 -0.2 -0.1" hi="0.24 0.2 0.5"/>
    <fluid_box name="water" lo="-0.08 -0.08 0" hi="0.12 0.08 0.24" hydrostatic="true"/>
    <tank lo="-0.08 -0.08 0" hi="0.12 0.08 0.3"/>
    <gauge name="p1" quantity="pressure" point="0.06 0.04 0.1" interval="0.001"/>
  </fluid>
</kelp>
"""
# A 2D jet that leaves the domain's top and is removed (outflow="remove", from
# test_reliability.py): its checkpoint at t = 0.17 s holds the removed particles.
JET = """<kelp name="ckpt_jet">
  <run mode="dynamic" end_time="0.25" output_interval="0.05" checkpoint_interval="0.17"/>
  <fluid dimension="2" dp="0.01" c0="20" deterministic="true">
    <domain lo="-0.5 0 -0.1" hi="1 0 0.3" outflow="remove" max_removed_fraction="0.6"/>
    <fluid_box name="jet" lo="0 0 0" hi="0.1 0 0.1" velocity="0 0 2" hydrostatic="false"/>
    <fluid_box name="rest" lo="0.5 0 0" hi="0.6 0 0.1" hydrostatic="false"/>
  </fluid>
</kelp>
"""
JET_PARTICLES = 100  # the jet's lattice points

# The cantilever shortened, with checkpoints.
STEM_SETS = ["--set", "run.end_time=1.5", "--set", "run.checkpoint_interval=0.25", "--set",
             "stem.segments=10"]
STEM_RTOL, STEM_ATOL = 1e-6, 1e-9  # <solver rtol atol> of cantilever_dynamic.xml


def env():
    return dict(os.environ, OMP_NUM_THREADS="1")


def run(*args, timeout=300):
    return subprocess.run([KELP, *args], capture_output=True, text=True, timeout=timeout,
                          env=env())


def h5_entries(path):
    """Every dataset's values and every attribute of an HDF5 file, by path."""
    out = {}
    with h5py.File(path, "r") as f:
        for k, v in f.attrs.items():
            out["@" + k] = v

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()]
            for k, v in obj.attrs.items():
                out[name + "@" + k] = v
        f.visititems(visit)
    return out


def start_and_wait_for_checkpoint(args, out):
    """Starts `kelp run ARGS --out OUT` and returns it once OUT/checkpoint.h5 exists."""
    p = subprocess.Popen([KELP, "run", *args, "--out", out, "--quiet"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=env())
    path = os.path.join(out, "checkpoint.h5")
    deadline = time.monotonic() + 120
    while not os.path.exists(path):
        if p.poll() is not None or time.monotonic() > deadline:
            p.kill()
            raise AssertionError("no checkpoint appeared: " + p.communicate()[1])
        time.sleep(0.01)
    return p


def kill_once_checkpointed(args, out, delay=0.0):
    """Starts `kelp run ARGS --out OUT`, kills it with SIGKILL `delay` s after its first
    checkpoint appears, and returns the finished process."""
    p = start_and_wait_for_checkpoint(args, out)
    time.sleep(delay)
    p.kill()
    p.communicate()
    return p


class Checkpoint(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = cls.tmp.name
        cls.case = os.path.join(cls.dir, "tank.xml")
        with open(cls.case, "w") as f:
            f.write(TANK)
        cls.reference = os.path.join(cls.dir, "reference")
        r = run("run", cls.case, "--out", cls.reference, "--quiet")
        assert r.returncode == 0, r.stdout + r.stderr

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def assert_bitwise_equal(self, a, b):
        names = sorted(n for n in os.listdir(a) if n != "checkpoint.h5")
        self.assertEqual(names, sorted(n for n in os.listdir(b) if n != "checkpoint.h5"))
        for name in names:
            pa, pb = os.path.join(a, name), os.path.join(b, name)
            if not name.endswith(".h5"):
                with open(pa, "rb") as fa, open(pb, "rb") as fb:
                    self.assertEqual(fa.read(), fb.read(), name)
                continue
            x, y = h5_entries(pa), h5_entries(pb)
            self.assertEqual(sorted(x), sorted(y), name)
            for key in x:
                u, v = np.asarray(x[key]), np.asarray(y[key])
                self.assertEqual(u.shape, v.shape, name + ":" + key)
                if u.dtype.kind in "fc":
                    self.assertEqual(u.tobytes(), v.tobytes(), name + ":" + key)
                else:
                    self.assertTrue(np.array_equal(u, v), name + ":" + key)

    def test_sigkill_at_a_random_step_then_resume_is_bitwise_identical(self):
        out = os.path.join(self.dir, "killed")
        p = kill_once_checkpointed([self.case], out, random.uniform(0.0, 1.0))
        self.assertEqual(p.returncode, -signal.SIGKILL, "the run ended before the kill")
        with h5py.File(os.path.join(out, "checkpoint.h5"), "r") as f:
            t_checkpoint = f["run/time"][0]
        self.assertGreater(t_checkpoint, 0.0)
        r = run("run", self.case, "--out", out, "--resume", "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assert_bitwise_equal(self.reference, out)

    def test_sigterm_writes_a_checkpoint_and_the_command_resumes_bitwise(self):
        # With wall-clock checkpoints too (taken at steps that differ from run to run: writing
        # them must not change the state), and a --set that the printed command carries.
        out = os.path.join(self.dir, "stopped")
        p = subprocess.Popen([KELP, "run", self.case, "--out", out, "--quiet", "--set",
                              "run.checkpoint_wall_interval=0.1"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env())
        fluid = os.path.join(out, "fluid.h5")
        while not os.path.exists(fluid):
            time.sleep(0.01)
        time.sleep(random.uniform(0.3, 1.0))
        p.send_signal(signal.SIGTERM)
        _, stderr = p.communicate(timeout=120)
        self.assertEqual(p.returncode, 143, stderr)
        self.assertIn("checkpoint.h5 written; to resume:", stderr)
        with h5py.File(fluid, "r") as f:
            status = f.attrs["status"]
            status = status.decode() if isinstance(status, bytes) else status
            self.assertTrue(status.startswith("interrupted at t = "), status)
        command = shlex.split(stderr.strip().splitlines()[-1])
        self.assertEqual(command[-1], "--resume")
        self.assertIn("run.checkpoint_wall_interval=0.1", command)
        r = subprocess.run(command, capture_output=True, text=True, timeout=300, env=env())
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assert_bitwise_equal(self.reference, out)

    def test_removed_fluid_resumes_bitwise(self):
        # Killed as soon as the checkpoint exists (a run that finished first is resumed all
        # the same: the output after the checkpoint is cut and written again).
        case = os.path.join(self.dir, "jet.xml")
        with open(case, "w") as f:
            f.write(JET)
        full = os.path.join(self.dir, "jet_full")
        r = run("run", case, "--out", full, "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        out = os.path.join(self.dir, "jet_killed")
        kill_once_checkpointed([case], out)
        with h5py.File(os.path.join(out, "checkpoint.h5"), "r") as f:
            self.assertEqual(f["fluid/removed/id"].shape, (JET_PARTICLES,))
        r = run("run", case, "--out", out, "--resume", "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assert_bitwise_equal(full, out)

    def test_sub_resolution_morison_stem_resumes_bitwise(self):
        # xmlcases/morison_stem_channel.xml (a stem of <coupling model="morison"> in a periodic
        # channel): its chain, sampled flow, impulse and work in the checkpoint.
        case = os.path.join(SRC, "xmlcases", "morison_stem_channel.xml")
        sets = ["--set", "fluid.deterministic=true", "--set", "run.end_time=0.2",
                "--set", "run.checkpoint_interval=0.1"]
        full = os.path.join(self.dir, "morison_full")
        r = run("run", case, "--out", full, "--quiet", *sets)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        out = os.path.join(self.dir, "morison_killed")
        kill_once_checkpointed([case, *sets], out)
        self.assertTrue(any(k.endswith("work")
                            for k in h5_entries(os.path.join(out, "checkpoint.h5"))))
        r = run("run", case, "--out", out, "--resume", "--quiet", *sets)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assert_bitwise_equal(full, out)

    def test_nesting_record_resumes_bitwise(self):
        # xmlcases/nested_window2d_coarse.xml (a window writing a <nesting_record>): the record
        # is cut to the checkpoint's samples and continued.
        case = os.path.join(SRC, "xmlcases", "nested_window2d_coarse.xml")
        sets = ["--set", "fluid.deterministic=true", "--set", "run.end_time=0.3",
                "--set", "run.checkpoint_interval=0.15"]
        full = os.path.join(self.dir, "nested_full")
        r = run("run", case, "--out", full, "--quiet", *sets)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        out = os.path.join(self.dir, "nested_killed")
        kill_once_checkpointed([case, *sets], out, random.uniform(0.0, 0.5))
        r = run("run", case, "--out", out, "--resume", "--quiet", *sets)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with h5py.File(os.path.join(out, "fine.h5"), "r") as f:
            self.assertEqual(f["record/time"].shape, (31,))  # every 0.01 s from 0 to 0.3 s
        self.assert_bitwise_equal(full, out)

    def test_stem_only_case_resumes_within_the_integrator_tolerance(self):
        full = os.path.join(self.dir, "stem_full")
        r = run("run", CANTILEVER, "--out", full, "--quiet", *STEM_SETS)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        out = os.path.join(self.dir, "stem_killed")
        kill_once_checkpointed([CANTILEVER, *STEM_SETS], out)
        r = run("run", CANTILEVER, "--out", out, "--quiet", "--resume", *STEM_SETS)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with h5py.File(os.path.join(full, "results.h5"), "r") as a, \
                h5py.File(os.path.join(out, "results.h5"), "r") as b:
            np.testing.assert_array_equal(a["stems/stem/time"][:], b["stems/stem/time"][:])
            nodes = a["stems/stem/nodes"][:]
            amplitude = np.max(np.abs(nodes[:, -1, 2]))
            tol = 10 * (STEM_ATOL + STEM_RTOL * amplitude)
            np.testing.assert_allclose(b["stems/stem/nodes"][:], nodes, rtol=0, atol=tol)
            self.assertEqual(b.attrs["status"], a.attrs["status"])
        with open(os.path.join(full, "stem_tip.csv")) as fa, \
                open(os.path.join(out, "stem_tip.csv")) as fb:
            ta = np.loadtxt(fa, delimiter=",", skiprows=1)
            tb = np.loadtxt(fb, delimiter=",", skiprows=1)
        self.assertEqual(ta.shape, tb.shape)
        np.testing.assert_array_equal(ta[:, 0], tb[:, 0])
        # A fresh run into the directory removes the checkpoint of the earlier one.
        self.assertTrue(os.path.exists(os.path.join(full, "checkpoint.h5")))
        r = run("run", CANTILEVER, "--out", full, "--quiet", "--set", "run.end_time=0.1")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertFalse(os.path.exists(os.path.join(full, "checkpoint.h5")))

    def test_resume_refuses_a_missing_foreign_or_damaged_checkpoint(self):
        out = os.path.join(self.dir, "errors")
        kill_once_checkpointed([self.case], out)
        path = os.path.join(out, "checkpoint.h5")
        fluid = os.path.join(out, "fluid.h5")
        with open(fluid, "rb") as f:
            before = f.read()
        with self.subTest("another case"):
            r = run("run", self.case, "--out", out, "--resume", "--set", "stem.density=300")
            self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
            self.assertIn(path + ": the checkpoint belongs to another case", r.stderr)
            self.assertIn('density="300"', r.stderr)
        with open(path, "rb") as f:
            good = f.read()
        with self.subTest("truncated"):
            with open(path, "wb") as f:
                f.write(good[: len(good) // 2])
            r = run("run", self.case, "--out", out, "--resume")
            self.assertEqual(r.returncode, 4, r.stdout + r.stderr)
            self.assertIn("checkpoint '%s'" % path, r.stderr)
            self.assertIn("damaged or truncated", r.stderr)
        with self.subTest("damaged particle data"):
            with h5py.File(os.path.join(self.reference, "checkpoint.h5"), "r") as f:
                offset = f["fluid/particles/pos"].id.get_chunk_info(0).byte_offset
            damaged = bytearray(good)
            damaged[offset + 64: offset + 72] = b"\xff" * 8
            with open(path, "wb") as f:
                f.write(bytes(damaged))
            r = run("run", self.case, "--out", out, "--resume")
            self.assertEqual(r.returncode, 4, r.stdout + r.stderr)
            self.assertIn("checkpoint '%s'" % path, r.stderr)
        with self.subTest("missing"):
            os.remove(path)
            r = run("run", self.case, "--out", out, "--resume")
            self.assertEqual(r.returncode, 4, r.stdout + r.stderr)
            self.assertIn("no checkpoint '%s'" % path, r.stderr)
        with open(fluid, "rb") as f:
            self.assertEqual(f.read(), before, "a refused --resume changed fluid.h5")


if __name__ == "__main__":
    unittest.main()
