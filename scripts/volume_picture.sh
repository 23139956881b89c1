#!/bin/bash
# Picture of a sample's shadow surfaces (README): `shadowvol volume` on the sample with its
# scene's light, then the model and the surfaces as a POV-Ray scene (bench/pov_scene.cpp),
# ray-traced. Usage: scripts/volume_picture.sh [BUILD_DIR] [OUT.png]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
png="${2:-$here/docs/images/torus_sphere_volume.png}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$build/cli/shadowvol" volume "$here/samples/torus_sphere.step" --scene "$here/samples/torus_sphere.scene" \
  -o "$tmp/volume.step" --report "$tmp/volume.json"
"$build/bench/sv_pov_scene" "$here/samples/torus_sphere.step" "$tmp/volume.step" -o "$tmp/scene.pov" \
  --light dir:-1,-0.3,-0.5 --eye 5,-9,6 --target -0.8,-0.5,1 --up 0,0,1 --fov 40 --ruling 0.3
povray -D +W1000 +H700 +A0.1 "+O$tmp/out.png" "$tmp/scene.pov" 2>"$tmp/povray.log" || { tail -5 "$tmp/povray.log"; exit 1; }
mkdir -p "$(dirname "$png")"
mv "$tmp/out.png" "$png"
echo "wrote $png"
