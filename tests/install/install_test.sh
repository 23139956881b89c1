#!/usr/bin/env bash
# `cmake --install` into a fresh prefix, then the installed command run from there (label
# "install"): --version names the project's version; `info` on a sample exits 0 and prints what
# the build tree's command prints; the Python module, when the build has it, imports from
# the prefix's site-packages with the project's version, and `shadowvol batch` runs the
# installed shadowvol-batch over a sample.
# Usage: install_test.sh BUILD_DIR BUILT_SHADOWVOL SAMPLES_DIR VERSION [PYTHON PYTHON_INSTALL_DIR]
set -euo pipefail
build=$1 built=$2 samples=$3 version=$4 python=${5:-} pydir=${6:-}
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
fail() { echo "install_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" >/dev/null
exe=$prefix/bin/shadowvol
[ -x "$exe" ] || fail "$exe not installed"

out=$("$exe" --version) || fail "$exe --version exited $?"
case "$out" in "shadowvol $version "*) ;; *) fail "--version printed '$out', not 'shadowvol $version ...'" ;; esac

# The sphere-and-torus sample, run from inside the prefix: the same report as the built command
# (but for its `time:` line), naming its 8 faces.
sample=$samples/torus_sphere.step
got=$(cd "$prefix" && "$exe" info "$sample") || fail "installed info $sample exited $?"
want=$("$built" info "$sample") || fail "built info $sample exited $?"
[ "$(grep -v '^time:' <<<"$got")" = "$(grep -v '^time:' <<<"$want")" ] || fail "installed and built info differ on $sample"
faces=$(sed -n 's/^faces: *\([0-9][0-9]*\) .*/\1/p' <<<"$got")
[ "$faces" = 8 ] || fail "info counted '$faces' faces in $sample, not 8 (the sphere, the torus, 6 planes)"

if [ -n "$python" ]; then
  got=$(cd "$prefix" && PYTHONPATH="$prefix/$pydir" "$python" -c \
        'import shadowvol, sys; print(shadowvol.__version__, shadowvol.__file__)') || fail "the module does not import from $prefix/$pydir"
  case "$got" in "$version $prefix/$pydir/"*) ;; *) fail "imported '$got', not version $version from $prefix/$pydir" ;; esac
  # `shadowvol batch` (the installed shadowvol-batch beside it, the package from the prefix) over
  # the sample, one local worker, without PYTHONPATH: done, its summary and outputs in the prefix.
  [ -x "$prefix/bin/shadowvol-batch" ] || fail "$prefix/bin/shadowvol-batch not installed"
  (cd "$prefix" && env -u PYTHONPATH "$exe" batch silhouettes "$sample" --light dir:0,0,-1 --out "$prefix/batch" --workers 1 --quiet 2>/dev/null) \
    || fail "installed shadowvol batch on $sample exited $?"
  grep -q '"status": "done"' "$prefix/batch/summary.json" && [ -s "$prefix/batch/torus_sphere.step/light_1.brep" ] \
    || fail "installed shadowvol batch: $sample not done ($(cat "$prefix/batch/summary.json"))"
  "$python" -c 'import json, sys; r = json.load(open(sys.argv[1])); sys.exit(r["worker"] is None)' "$prefix/batch/torus_sphere.step/batch.json" \
    || fail "installed shadowvol batch: no worker recorded"
fi
echo "install_test: $exe --version: $out; info: $faces faces${python:+; module from $prefix/$pydir}"
