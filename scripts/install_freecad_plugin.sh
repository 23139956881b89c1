#!/usr/bin/env bash
# Install the shadowvol FreeCAD plugin for the current user: build the Python module (Release,
# in BUILD_DIR), then make FreeCAD's user Mod folder hold ShadowVol/ with links to the plugin's
# files (plugins/freecad/) and to the built module. FreeCAD loads it at its next start
# (workbench "ShadowVol"; in the Python console: import shadowvol_freecad).
# Usage: scripts/install_freecad_plugin.sh [BUILD_DIR] [--no-build]
#   BUILD_DIR   default build/ (configured by scripts/setup.sh if it is not yet)
#   --no-build  link only (the module must be built already; the plugin's test uses this)
#   FREECAD_MOD_DIR=DIR overrides the Mod folder (default: FreeCAD's user data dir + Mod/)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build"
do_build=1
for a in "$@"; do
  case "$a" in
    --no-build) do_build=0 ;;
    -*) echo "install_freecad_plugin.sh: unknown option $a" >&2; exit 2 ;;
    *) build=$a ;;
  esac
done

if [ "$do_build" -eq 1 ]; then
  if [ ! -f "$build/CMakeCache.txt" ]; then
    "$here/scripts/setup.sh" "$build"
  fi
  cmake --build "$build" --target sv_python -j "$(nproc)"
fi
# The package build/python/shadowvol/ (the compiled module inside, plus batch.py).
module=$(ls "$build"/python/shadowvol/shadowvol*.so 2>/dev/null | head -n 1 || true)
if [ -z "$module" ]; then
  echo "install_freecad_plugin.sh: no Python module in $build/python (configure with python3-dev and pybind11-dev, SV_PYTHON=ON)" >&2
  exit 1
fi

# FreeCAD's user Mod folder (Debian's 0.20: ~/.local/share/FreeCAD/Mod), asked from FreeCAD.
mod=${FREECAD_MOD_DIR:-}
if [ -z "$mod" ]; then
  command -v freecadcmd >/dev/null || { echo "install_freecad_plugin.sh: freecadcmd not found (apt-get install freecad)" >&2; exit 1; }
  data=$(freecadcmd -c "import FreeCAD; print('SV_USER_DATA=' + FreeCAD.getUserAppDataDir())" 2>/dev/null | sed -n 's/^SV_USER_DATA=//p' | tail -n 1)
  [ -n "$data" ] || data="$HOME/.local/share/FreeCAD/"
  mod="${data%/}/Mod"
fi
target="$mod/ShadowVol"
mkdir -p "$target"
for f in "$here"/plugins/freecad/*.py; do ln -sfn "$f" "$target/$(basename "$f")"; done
rm -f "$target"/shadowvol*.so  # the module itself, as earlier versions linked it
ln -sfn "$(cd "$(dirname "$module")" && pwd)" "$target/shadowvol"
echo "install_freecad_plugin.sh: plugin linked into $target (package shadowvol/, module $(basename "$module"))"
