#!/usr/bin/env bash
# The main job on a bundled sample: install what is missing, build, then for the torus-and-
# sphere scene and its preset light (samples/torus_sphere.scene) write into out/:
#   torus_sphere_silhouettes.step/.json  every contour as curves, with the report;
#   torus_sphere_volume.step/.json       the shadow surfaces (one compound per light), report;
#   torus_sphere_volume.png              the scene and its shadow surfaces, ray-traced by
#                                        POV-Ray (until shadowvol's own renderer, issue 6).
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
"$here/scripts/volume_picture.sh" "$here/build" "$out/torus_sphere_volume.png"
echo "demo: wrote $out/torus_sphere_volume.step, $out/torus_sphere_volume.json and $out/torus_sphere_volume.png"
