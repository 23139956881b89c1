#!/usr/bin/env bash
# The main job on a bundled sample: install what is missing, build, then for the torus-and-
# sphere scene and its preset light (samples/torus_sphere.scene) write into out/:
#   torus_sphere_silhouettes.step/.json  every contour as curves, with the report;
#   torus_sphere_volume.step/.json       the shadow surfaces (one compound per light), report;
#   torus_sphere.png                     the scene rendered with its shadows (shadowvol render,
#                                        reusing the volume file), and its shadow mask.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/setup.sh" "$here/build"
out="$here/out"
mkdir -p "$out"
sv="$here/build/cli/shadowvol"
model="$here/samples/torus_sphere.step"
scene="$here/samples/torus_sphere.scene"
"$sv" info "$model"
"$sv" silhouettes "$model" --scene "$scene" -o "$out/torus_sphere_silhouettes.step" --report "$out/torus_sphere_silhouettes.json"
"$sv" volume "$model" --scene "$scene" -o "$out/torus_sphere_volume.step" --report "$out/torus_sphere_volume.json"
"$sv" render "$model" --scene "$scene" --volumes "$out/torus_sphere_volume.step" -o "$out/torus_sphere.png" \
  --shadow-mask "$out/torus_sphere_mask.png" --report "$out/torus_sphere_render.json"
echo "demo: wrote $out/torus_sphere_volume.step (.json), $out/torus_sphere.png and $out/torus_sphere_mask.png"
