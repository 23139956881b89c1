#!/usr/bin/env bash
# The main job on a bundled sample: install what is missing, build, then compute the silhouette
# curves of the torus-and-sphere scene for its preset light (samples/torus_sphere.scene) and
# write them as STEP with a JSON report into out/.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/setup.sh" "$here/build"
out="$here/out"
mkdir -p "$out"
sv="$here/build/cli/shadowvol"
"$sv" info "$here/samples/torus_sphere.step"
"$sv" silhouettes "$here/samples/torus_sphere.step" --scene "$here/samples/torus_sphere.scene" \
  -o "$out/torus_sphere_silhouettes.step" --report "$out/torus_sphere_silhouettes.json"
echo "demo: wrote $out/torus_sphere_silhouettes.step and $out/torus_sphere_silhouettes.json"
