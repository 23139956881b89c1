#!/usr/bin/env bash
# The oracle of `access --search` (issue #16) on the samples and three real parts: each part's
# `shadowvol access --search`, then bench/search_oracle.cpp's 4,000 Fibonacci directions
# evaluated one by one by the tests' mesh oracle, and the search's direction by the same oracle.
# Usage: bench/search_oracle.sh BUILD_DIR OUT_DIR [DIRECTIONS=4000] [PART ...]
#   (default parts: the five samples and t20_data, mambo_s34, wrenchnut of ../shared/data/step)
set -euo pipefail
build=${1:?usage: search_oracle.sh BUILD_DIR OUT_DIR [DIRECTIONS]}
out=${2:?usage: search_oracle.sh BUILD_DIR OUT_DIR [DIRECTIONS]}
dirs=${3:-4000}
shift $(( $# < 3 ? $# : 3 ))
here=$(cd "$(dirname "$0")/.." && pwd)
shared=${SV_SHARED_STEP_DIR:-$here/../shared/data/step}
mkdir -p "$out"
status=0
parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=("$here"/samples/{part_undercut,part_draft,pawn,torus_sphere,teapot_mug}.step
                                 "$shared"/t20_data.step "$shared"/mambo_s34.step "$shared"/wrenchnut.stp)
for part in "${parts[@]}"; do
  name=$(basename "${part%.*}")
  if [ ! -f "$part" ]; then echo "$name: $part not present, skipped"; continue; fi
  t0=$(date +%s.%N)
  "$build/cli/shadowvol" access "$part" --search -o "$out/${name}_search.step" --report "$out/${name}_search.json" -q
  t1=$(date +%s.%N)
  printf '%s: access --search %.1f s\n' "$name" "$(echo "$t1 - $t0" | bc)"
  "$build/bench/sv_search_oracle" "$part" "$out/${name}_search.json" --directions "$dirs" || status=1
done
exit $status
