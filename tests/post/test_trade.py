"""kelp-post trade on a synthetic sweep.csv with known answers: the runs drawn, the Pareto
front against a brute-force one, the figure's markers and lines against the table, the
fitted order 2 of e = C N^-2, and the command end to end."""
import csv
import itertools
import os
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np

from kelp_post import trade
from kelp_post import plotting

KELP_POST = Path(__file__).resolve().parents[2] / "tools" / "kelp-post"
HEADER = ["stem.segments", "solver.rtol", "exit_code", "repeats", "wall_s", "wall_min_s",
          "cpu_s", "peak_rss_MiB", "particles", "steps", "tip_error_rel", "rmse_z_m"]


def write_sweep(path):
    """N x rtol with e = 0.8 N^-2 (rtol 1e-8) or 0.8 N^-2 + 1e-4 (rtol 1e-5); wall = N/50
    (+0.05 for the tight tolerance); N = 80, rtol 1e-5 failed; the finest has rmse 0."""
    rows = []
    for n, rtol in itertools.product([5, 10, 20, 40, 80], ["1e-5", "1e-8"]):
        e = 0.8 / n**2 + (1e-4 if rtol == "1e-5" else 0.0)
        wall = n / 50 + (0.05 if rtol == "1e-8" else 0.0)
        code = 3 if (n == 80 and rtol == "1e-5") else 0
        rmse = 0.0 if (n == 80 and rtol == "1e-8") else e
        rows.append([n, rtol, code, 1, wall, wall, wall * 0.9, 20, 0, 100 * n, e, rmse])
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(HEADER)
        w.writerows(rows)
    return rows


def brute_front(t, e):
    """Runs not dominated: no other run at most as slow with a smaller error, or faster
    with at most the same error."""
    keep = []
    for i in range(len(t)):
        dominated = any((t[j] <= t[i] and e[j] < e[i]) or (t[j] < t[i] and e[j] <= e[i])
                        for j in range(len(t)) if j != i)
        if not dominated:
            keep.append(i)
    return sorted(keep, key=lambda i: t[i])


class Trade(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)
        self.rows = write_sweep(self.dir / "sweep.csv")

    def tearDown(self):
        self.tmp.cleanup()

    def test_runs_front_and_figure_come_from_the_table(self):
        sw = trade.read_sweep(self.dir)
        self.assertEqual(sw.keys, ["stem.segments", "solver.rtol"])
        tr = trade.trade(sw)
        self.assertEqual(tr.error, "tip_error_rel")
        ok = [r for r in self.rows if r[2] == 0]
        np.testing.assert_allclose(tr.t, [r[4] for r in ok])
        np.testing.assert_allclose(tr.e, [r[10] for r in ok])
        self.assertEqual(tr.labels[0], "segments=5, rtol=1e-5")
        self.assertEqual([lab for lab, _ in tr.left_out], ["segments=80, rtol=1e-5"])
        self.assertEqual(list(tr.front), brute_front(tr.t, tr.e))

        conv = trade.convergence_along(sw, tr)
        fig = plotting.plot_trade(tr, conv, "t")
        ax, ax2 = fig.axes[0], fig.axes[1]
        lines = {ln.get_gid(): ln for ln in ax.get_lines()}
        np.testing.assert_allclose(lines["runs"].get_xdata(), [r[4] for r in ok])
        np.testing.assert_allclose(lines["runs"].get_ydata(), [r[10] for r in ok])
        front = brute_front(tr.t, tr.e)
        np.testing.assert_allclose(lines["front"].get_xdata(), tr.t[front])
        np.testing.assert_allclose(lines["front"].get_ydata(), tr.e[front])
        self.assertEqual(sorted(t.get_text() for t in ax.texts),
                         sorted(f"{r[0]}, {r[1]}" for r in ok))
        self.assertEqual(ax.get_legend().get_title().get_text(), "labels: segments, rtol")
        self.assertEqual(ax.get_xscale(), "log")
        self.assertEqual(ax.get_yscale(), "log")
        # right panel: error against N per rtol; e = 0.8 N^-2 has order 2 exactly
        legend = [t.get_text() for t in ax2.get_legend().get_texts()]
        self.assertIn("rtol=1e-8: order 2.00", legend)
        tight = {ln.get_gid(): ln for ln in ax2.get_lines()}["convergence1"]
        np.testing.assert_allclose(tight.get_xdata(), [5, 10, 20, 40, 80])
        np.testing.assert_allclose(tight.get_ydata(), 0.8 / np.array([5, 10, 20, 40, 80])**2)

    def test_rmse_column_leaves_out_the_reference_run(self):
        tr = trade.trade(trade.read_sweep(self.dir), error="rmse_z_m", time="cpu_s")
        self.assertEqual(len(tr.t), 8)  # 10 runs, one failed, the reference has error 0
        self.assertTrue(any("the reference run" in why for _, why in tr.left_out))
        np.testing.assert_allclose(tr.t, [r[6] for r in self.rows if r[2] == 0 and r[11] > 0])

    def test_command_end_to_end(self):
        r = subprocess.run([sys.executable, str(KELP_POST), "trade", str(self.dir)],
                           capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"})
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("fitted order along stem.segments (rtol=1e-8): p = 2.00", r.stdout)
        self.assertTrue((self.dir / "trade_tip_error_rel.png").stat().st_size > 10000)
        r = subprocess.run([sys.executable, str(KELP_POST), "trade", str(self.dir),
                            "--error", "nosuch"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("no column 'nosuch'", r.stderr)
        r = subprocess.run([sys.executable, str(KELP_POST), "trade", str(self.dir / "x")],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("no such file", r.stderr)


if __name__ == "__main__":
    unittest.main()
