#!/usr/bin/env bash
# Convergence study (an example, not a test): the static cantilever at N = 5 ... 80 segments,
# tip deflection against q L^4 / (8 E I), with the fitted order drawn by kelp-post.
# Usage: examples/segment_convergence.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}
out=${2:-out/segment_convergence}
mkdir -p "$out"
table="$out/convergence.csv"
echo "segments,tip_error_rel,wall_s" > "$table"
for n in 5 10 20 40 80; do
  start=$(date +%s.%N)
  "$build/tools/kelp" run xmlcases/cantilever_static.xml --out "$out/N$n" --quiet \
    --set stem.segments=$n
  end=$(date +%s.%N)
  /usr/bin/python3 - "$out/N$n/stem_tip.csv" "$n" "$start" "$end" >> "$table" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
E, D, L, q = 0.82e6, 0.01, 0.25, 0.002          # xmlcases/cantilever_static.xml
ref = q * L**4 / (8 * E * math.pi * D**4 / 64)
err = abs(-float(rows[-1]["z_m"]) - ref) / ref
print(f"{sys.argv[2]},{err:.6e},{float(sys.argv[4]) - float(sys.argv[3]):.3f}")
PY
done
cat "$table"
/usr/bin/python3 tools/kelp-post convergence "$table" --x segments --y tip_error_rel --out "$out"
