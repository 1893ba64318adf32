"""Every shipped case (xmlcases/*.xml) runs to its end time: `kelp run` exits 0, prints the
completed summary, and the output's status is "completed" with its last frame at the end time
(fluid.h5 or results.h5). KELP_SHIPPED_CASES=short (the default suite) runs each case
shortened with --set run.end_time=... to a few seconds of wall time; KELP_SHIPPED_CASES=full
(label validation) runs each as shipped. ctest runs one case per test
(tools.shipped_short.CASE, tools.shipped_full.CASE: KELP_SHIPPED_CASE). A case added to
xmlcases/ without a row here fails.

Run by ctest with Debian's python3: KELP_BIN and KELP_SOURCE_DIR come from the environment."""
import glob
import os
import subprocess
import tempfile
import unittest

import h5py

KELP = os.environ["KELP_BIN"]
SRC = os.environ["KELP_SOURCE_DIR"]
MODE = os.environ.get("KELP_SHIPPED_CASES", "short")
ONLY = os.environ.get("KELP_SHIPPED_CASE")  # full mode: one case per ctest test

# Shortened end time [s] of each case in the default suite (None: runs whole, it is quick).
SHORT_END = {
    "cantilever_static": None,
    "cantilever_dynamic": None,
    "stem_in_current": None,
    "canopy_morison_current": None,
    "stem_in_waves_morison": 1.4,
    "still_tank2d": 0.05,
    "dambreak2d": 0.05,
    "lobovsky2d": 0.04,
    "hydrostatic_tank": 0.004,
    "flume2d_regular": 0.1,
    "meadow_flume2d": 0.1,
    "morison_stem_channel": 0.02,
    "flume3d_regular": 0.004,
    "stem_in_waves": 0.002,
    "stem_in_waves_short": 0.004,
    "wave_window2d": 0.05,
    "jonswap_window2d": 0.05,
    "wave_window3d": 0.004,
    "stem_in_waves_window": 0.004,
    "nested_window2d_coarse": 0.05,
    "nested_window2d_fine": 0.05,
    "nested_window3d_coarse": 0.02,
    "nested_window3d_fine": 0.02,
}

# A case that follows another's nesting record: that case, and its record's file name. The
# other case runs first (to the same end time) and the record's path is set on the command
# line.
RECORD_FROM = {"nested_window2d_fine": ("nested_window2d_coarse", "fine.h5"),
               "nested_window3d_fine": ("nested_window3d_coarse", "fine.h5")}


def run_case(name, out, end):
    args = [KELP, "run", os.path.join(SRC, "xmlcases", name + ".xml"), "--out", out,
            "--threads", os.environ.get("OMP_NUM_THREADS", "1")]
    if end is not None:
        args += ["--set", "run.end_time=%g" % end,
                 "--set", "run.output_interval=%g" % (end / 2)]
    if name in RECORD_FROM:
        source, record = RECORD_FROM[name]
        source_out = os.path.join(out, "record_source")
        r = run_case(source, source_out, end)
        if r.returncode != 0:
            return r
        args += ["--set", "fluid.wave_window.record=" + os.path.join(source_out, record)]
    return subprocess.run(args, capture_output=True, text=True, timeout=36000)


def shipped():
    return sorted(os.path.splitext(os.path.basename(p))[0]
                  for p in glob.glob(os.path.join(SRC, "xmlcases", "*.xml")))


def end_of(h5):
    with h5py.File(h5) as f:
        if "fluid" in f:
            t = f["fluid/time"][:]
        else:  # results.h5: every stem's series has the same time axis
            t = f["stems"][sorted(f["stems"])[0]]["time"][:]
        return f.attrs["status"], float(t[-1]) if len(t) else -1.0


class ShippedCases(unittest.TestCase):
    def test_every_case_has_a_row(self):
        self.assertEqual(sorted(SHORT_END), shipped())

    def test_every_case_runs_to_its_end(self):
        for name in shipped():
            if ONLY and name != ONLY:
                continue
            with self.subTest(case=name), tempfile.TemporaryDirectory() as out:
                end = SHORT_END.get(name) if MODE == "short" else None
                r = run_case(name, out, end)
                self.assertEqual(r.returncode, 0, r.stdout[-3000:] + r.stderr[-3000:])
                self.assertIn("kelp: completed", r.stdout + r.stderr)
                h5 = os.path.join(out, "fluid.h5")
                if not os.path.exists(h5):
                    h5 = os.path.join(out, "results.h5")
                status, last = end_of(h5)
                self.assertEqual(status, "completed")
                if end is not None:
                    self.assertAlmostEqual(last, end, delta=1e-9 * max(1.0, end))
                print("%s: ok, last frame at t = %g s" % (name, last), flush=True)


if __name__ == "__main__":
    unittest.main()
