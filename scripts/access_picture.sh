#!/usr/bin/env bash
# The README's accessibility picture: part_undercut as a two-plate mould pulled along
# (0.05, 0.03, -1), rendered from the OUT.step colours (no shadows), and its report.
# Usage: scripts/access_picture.sh [BUILD_DIR] [OUT_DIR]   (defaults: build, docs/images)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
out=${2:-$here/docs/images}
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$build/cli/shadowvol" access "$here/samples/part_undercut.step" --dir 0.05,0.03,-1 --mould \
  -o "$tmp/part_undercut_mould.step" --report "$out/part_undercut_mould.json"
"$build/cli/shadowvol" render "$tmp/part_undercut_mould.step" --scene "$here/samples/part_undercut.scene" \
  --light dir:0.3,0.5,-0.8 --no-shadows --size 700x490 -o "$out/part_undercut_mould.png"
echo "wrote $out/part_undercut_mould.png and $out/part_undercut_mould.json"
