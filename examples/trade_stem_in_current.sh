#!/usr/bin/env bash
# Speed-accuracy study (an example, not a test): the reference stem upright in a 0.1 m/s
# current (xmlcases/stem_in_current.xml, static reconfiguration, Morison drag + buoyancy) at
# segments N = 5 ... 80, for each drag law (constant C_D 1.95: the shipped case; Luhar & Nepf:
# the same case with drag="luhar_nepf", written to OUT_DIR, since a --set cannot remove the
# case's cd), the tip's streamwise position x against the shooting elastica
# (examples/elastica_reference.py). In a steady current the Luhar & Nepf law is at its floor
# C_D = 1.95 (KC -> infinity), so both laws must give the same stem: the second sweep is a
# check, not a trade.
# Expected time: the runs take 4.5 s of CPU; measured 11 s wall on a shared 2-core machine
# (docs/TRADE.md).
# Usage: examples/trade_stem_in_current.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}
out=${2:-out/trade_stem_in_current}
mkdir -p "$out"
/usr/bin/python3 examples/elastica_reference.py "$out/elastica.csv"
sed 's/drag="constant" cd="1.95"/drag="luhar_nepf"/' xmlcases/stem_in_current.xml \
  > "$out/stem_in_current_luhar_nepf.xml"
for law in constant luhar_nepf; do
  case_file=xmlcases/stem_in_current.xml
  [ "$law" = constant ] || case_file="$out/stem_in_current_luhar_nepf.xml"
  "$build/tools/kelp" sweep "$case_file" --out "$out/$law" \
    --vary stem.segments=5,10,20,40,80 --reference "$out/elastica.csv" || [ $? -eq 3 ]
  /usr/bin/python3 tools/kelp-post trade "$out/$law" --error rmse_x_m \
    --title "stem in a current, drag $law: tip x against the elastica"
done
