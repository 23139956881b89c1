#!/usr/bin/env bash
# The main job on a bundled sample: install, build, then run shadowvol on samples/torus_sphere.step.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/setup.sh" "$here/build"
out="$here/out"
mkdir -p "$out"
sv="$here/build/cli/shadowvol"
"$sv" info "$here/samples/torus_sphere.step"
