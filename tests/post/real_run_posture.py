"""Driver of post.real_run_posture: run a real case with kelp, then draw it with kelp-post.

usage: real_run_posture.py KELP CASE.xml RUN_DIR KELP_POST
Runs `KELP run CASE.xml --out RUN_DIR`, then `kelp-post posture RUN_DIR` and checks that
RUN_DIR/posture_<stem>.png exists and is a non-empty PNG. Exit 0 on success, 1 otherwise.
"""

import shutil
import subprocess
import sys
from pathlib import Path


def main(argv):
    if len(argv) != 5:
        print(__doc__, file=sys.stderr)
        return 1
    kelp, case, run_dir, kelp_post = argv[1], Path(argv[2]), Path(argv[3]), argv[4]
    if not case.is_file():
        print(f"real_run_posture: case file missing: {case}", file=sys.stderr)
        return 1
    shutil.rmtree(run_dir, ignore_errors=True)
    cmd = [kelp, "run", str(case), "--out", str(run_dir)]
    print("+", " ".join(cmd), flush=True)
    r = subprocess.run(cmd)
    if r.returncode != 0:
        print(f"real_run_posture: kelp exited with {r.returncode}", file=sys.stderr)
        return 1
    if not (run_dir / "results.h5").is_file():
        print(f"real_run_posture: kelp wrote no {run_dir / 'results.h5'}", file=sys.stderr)
        return 1
    cmd = [sys.executable, kelp_post, "posture", str(run_dir)]
    print("+", " ".join(cmd), flush=True)
    r = subprocess.run(cmd)
    if r.returncode != 0:
        print(f"real_run_posture: kelp-post exited with {r.returncode}", file=sys.stderr)
        return 1
    pngs = sorted(run_dir.glob("posture_*.png"))
    if not pngs or any(p.stat().st_size == 0 or
                       not p.read_bytes().startswith(b"\x89PNG") for p in pngs):
        print(f"real_run_posture: no non-empty posture_*.png in {run_dir}", file=sys.stderr)
        return 1
    print("real_run_posture: ok,", ", ".join(str(p) for p in pngs))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
