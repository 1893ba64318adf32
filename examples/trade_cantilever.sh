#!/usr/bin/env bash
# Speed-accuracy study (an example, not a test): the cantilever against its analytical
# solution with `kelp sweep`. Static: segments N = 5 ... 80 x IDA rtol 1e-4 ... 1e-10, tip
# deflection against q L^4 / (8 E I). Dynamic (2 first-mode periods, 1.7 s): N = 5 ... 40 x
# rtol 1e-4 ... 1e-8, period against 2 pi / omega1 and the tip history against the finest run.
# atol is set to 1e-14 so that rtol, not atol, governs the integration error.
# Expected time: the runs take 13 s (static) + 70 s (dynamic) of CPU; measured 2 min wall on a
# shared 2-core machine (docs/TRADE.md).
# Usage: examples/trade_cantilever.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}
out=${2:-out/trade_cantilever}
kelp="$build/tools/kelp"
post="/usr/bin/python3 tools/kelp-post"
# kelp sweep exits 3 when a run failed; its row is in sweep.csv and the plot leaves it out.
"$kelp" sweep xmlcases/cantilever_static.xml --out "$out/static" \
  --vary stem.segments=5,10,20,40,80 --vary solver.rtol=1e-4,1e-6,1e-8,1e-10 \
  --set solver.atol=1e-14 || [ $? -eq 3 ]
$post trade "$out/static" --title "cantilever, static: tip deflection vs q L^4/(8EI)"
"$kelp" sweep xmlcases/cantilever_dynamic.xml --out "$out/dynamic" \
  --vary stem.segments=5,10,20,40 --vary solver.rtol=1e-4,1e-6,1e-8 \
  --set solver.atol=1e-14 --set run.end_time=1.7 || [ $? -eq 3 ]
$post trade "$out/dynamic" --error period_error_rel \
  --title "cantilever, dynamic: first-mode period vs 2 pi/omega1"
$post trade "$out/dynamic" --error rmse_z_m --title "cantilever, dynamic: tip z vs the finest run"
