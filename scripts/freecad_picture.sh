#!/usr/bin/env bash
# The FreeCAD plugin's GUI commands in a real FreeCAD window under Xvfb
# (plugins/freecad/tests/gui_check.py: dialogs answered by a timer, bad selections and inputs,
# the colours), then the picture of the README: samples/part_undercut.step coloured by
# "Accessibility from direction" along the tilted vertical pull. The plugin is installed into a
# temporary HOME (the user's FreeCAD settings are not touched). Needs xvfb (apt-get install
# xvfb xauth) and a built module.
# Usage: scripts/freecad_picture.sh [BUILD_DIR] [OUT.png]   (default build/, docs/images/part_undercut_freecad.png)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$here/build"}
out=${2:-"$here/docs/images/part_undercut_freecad.png"}
command -v xvfb-run >/dev/null || { echo "freecad_picture.sh: xvfb-run not found (apt-get install xvfb xauth)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
HOME="$work" "$here/scripts/install_freecad_plugin.sh" "$build" --no-build
# FreeCAD's start page runs QtWebEngine, whose sandbox refuses to run as root.
HOME="$work" QTWEBENGINE_DISABLE_SANDBOX=1 SV_PART="$here/samples/part_undercut.step" SV_DIR="0.05,0.03,-1" \
  SV_OUT="$out" SV_LOG="$work/gui_check.log" \
  xvfb-run -a -s "-screen 0 1280x1024x24" freecad "$here/plugins/freecad/tests/gui_check.py" >"$work/freecad.log" 2>&1 || true
cat "$work/gui_check.log" 2>/dev/null || true
grep -q '^gui_check: done' "$work/gui_check.log" 2>/dev/null || { echo "freecad_picture.sh: the GUI check failed" >&2; tail -n 20 "$work/freecad.log" >&2; exit 1; }
echo "freecad_picture.sh: $out"
