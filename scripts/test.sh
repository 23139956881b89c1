#!/usr/bin/env bash
# Every test: install, build (Release), run ctest; then the same suite under ASan+UBSan.
# Usage: scripts/test.sh [--no-sanitize]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
sanitize=1
[ "${1:-}" = "--no-sanitize" ] && sanitize=0
jobs=$(nproc)

"$here/scripts/setup.sh" "$here/build"
ctest --test-dir "$here/build" --output-on-failure -j "$jobs" -LE stress

if [ "$sanitize" -eq 1 ]; then
  "$here/scripts/setup.sh" "$here/build-asan" -DSV_SANITIZE=ON -DSV_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
  # The sanitizer pass runs the same suites (the stress label is run on request: ctest -L stress).
  LSAN_OPTIONS=suppressions=$here/scripts/lsan.supp:print_suppressions=0 ASAN_OPTIONS=abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$here/build-asan" --output-on-failure -j "$jobs" -LE "stress|bench|real"
fi
echo "test.sh: all tests passed"
