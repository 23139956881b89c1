#!/usr/bin/env bash
# ctest freecad.plugin: install the plugin into a fresh HOME (only the links, the module is
# built) and run freecad_plugin_test.py under freecadcmd, headless. freecadcmd exits 0 on an
# uncaught exception; the script exits non-zero itself on any failure, and a run that did not
# reach its last line (no "freecad_plugin_test: done" marker) fails here too.
# Usage: run_freecad_test.sh FREECADCMD SOURCE_DIR BUILD_DIR SHADOWVOL_EXE WORK_DIR
set -euo pipefail
freecadcmd=$1 source=$2 build=$3 exe=$4 work=$5
rm -rf "$work"
mkdir -p "$work/home"
export HOME="$work/home"
"$source/scripts/install_freecad_plugin.sh" "$build" --no-build
log="$work/freecadcmd.log"
status=0
SV_SOURCE_DIR="$source" SV_SHADOWVOL_EXE="$exe" SV_WORK_DIR="$work" QT_QPA_PLATFORM=offscreen \
  "$freecadcmd" "$source/plugins/freecad/tests/freecad_plugin_test.py" >"$log" 2>&1 || status=$?
# The script's lines (FreeCAD's progress output may precede them on a line) and any traceback.
awk '/^Traceback/ { t = 1 } { i = index($0, "freecad_plugin_test: ") } i { print substr($0, i); next } t' "$log"
if [ "$status" -ne 0 ]; then
  echo "run_freecad_test.sh: freecadcmd exited with $status (log $log)" >&2
  exit 1
fi
if ! grep -q 'freecad_plugin_test: done' "$log"; then
  echo "run_freecad_test.sh: the test script did not run to its end (log $log)" >&2
  exit 1
fi
