#!/usr/bin/env bash
# Speed-accuracy study (an example, not a test): the reference stem in the reference wave with
# the prescribed-flow Morison model (xmlcases/stem_in_waves_morison.xml, 10 waves) at
# segments N = 5 ... 40 x drag law (constant C_D 1.95, Luhar & Nepf) x added-mass
# coefficient C_A (0, 1). Errors against the last run (N 40, Luhar & Nepf, C_A 1, the case's
# model): RMSE of the tip x over the whole record, and the sway and fluid force over the last
# 5 waves.
# Expected time: the runs take 62 s of CPU; measured 1 min 38 s wall on a shared 2-core machine
# (docs/TRADE.md).
# Usage: examples/trade_stem_in_waves_morison.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}
out=${2:-out/trade_stem_in_waves_morison}
"$build/tools/kelp" sweep xmlcases/stem_in_waves_morison.xml --out "$out" \
  --vary stem.segments=5,10,20,40 --vary hydrodynamics.drag=constant,luhar_nepf \
  --vary hydrodynamics.ca=0,1 || [ $? -eq 3 ]
/usr/bin/python3 tools/kelp-post trade "$out" --error rmse_x_m \
  --title "stem in waves, Morison: tip x against N 40, Luhar & Nepf, C_A 1"
