#!/usr/bin/env bash
# Every benchmark of issue 8, with its CSV files and PNG plots, into OUT_DIR (default bench-out):
#   models.csv faces.csv sweep.csv   shadowvol against Contap_Contour per face, tolerance 1e-7
#   tradeoff.csv tradeoff_*.png      time against error per model: shadowvol's tolerance sweep
#                                    1e-2..1e-10, Contap_Contour, HLRBRep_Algo, HLRBRep_PolyAlgo
#   pruning.csv                      the patch pruning turned off, same faces, same run
#   skipping.csv                     what each model and light skips, stage times
#   scaling_faces.csv/.png scaling_lights.csv/.png render_size.csv/.png render_offview.csv/.png
#   table1/                          the paper's Table 1 re-measured (table1.md, table1.csv, images)
# Installs what is missing and builds Release into build-bench (no tests) first.
# Usage: scripts/bench.sh [OUT_DIR] [--quick]   (--quick: one repetition on small inputs)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out="$here/bench-out"
quick=""
for a in "$@"; do
  if [ "$a" = "--quick" ]; then quick="--quick"; else out=$a; fi
done
build="$here/build-bench"
"$here/scripts/setup.sh" "$build" -DCMAKE_BUILD_TYPE=Release -DSV_BUILD_BENCH=ON -DSV_BUILD_TESTS=OFF
mkdir -p "$out"
start=$(date +%s)
reps=3
if [ -n "$quick" ]; then
  "$build/bench/silhouette_bench" "$out" --quick
  python3 "$here/bench/run_bench.py" "$build" "$out" --quick
else
  "$build/bench/silhouette_bench" "$out" --reps $reps --face-timeout 10 | tee "$out/silhouette_bench.txt"
  python3 "$here/bench/run_bench.py" "$build" "$out" --reps $reps --max-instances 1000
  python3 "$here/bench/table1.py" "$build" "$out/table1" --reps $reps --reps-large 1
fi
rm -rf "$out/tmp"
echo "bench: wrote $out in $(( $(date +%s) - start )) s (after the build)"
