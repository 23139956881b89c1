#!/usr/bin/env bash
# Every test: install, build (Release), run ctest; then the same suite under ASan+UBSan; then
# the libFuzzer targets for a bounded time (clang); then the stress label (Release build).
# Usage: scripts/test.sh [--no-sanitize] [--no-fuzz] [--no-stress]
#   SV_FUZZ_SECONDS=N   seconds per fuzz target (default 30)
#   SV_STRESS_FACES=N   random faces of the stress pass (default 1000; SV_STRESS=0 = --no-stress)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
sanitize=1
fuzz=1
stress=${SV_STRESS:-1}
for a in "$@"; do
  case "$a" in
    --no-sanitize) sanitize=0 ;;
    --no-fuzz) fuzz=0 ;;
    --no-stress) stress=0 ;;
    --stress) stress=1 ;;  # the default; kept for older command lines
    *) echo "test.sh: unknown option $a (see the usage at the top of the script)" >&2; exit 2 ;;
  esac
done
jobs=$(nproc)

# Functions over 120 lines in shadowvol/ occ_bridge/ render/ cli/ (style guide), beyond the
# listed exceptions of scripts/long_functions_allowed.txt: fails before anything is built.
python3 "$here/scripts/long_functions.py"
"$here/scripts/setup.sh" "$here/build"
ctest --test-dir "$here/build" --output-on-failure -j "$jobs" -LE "stress|sweep"
# A clone without the real parts: every `real` test must skip (naming the folder), not fail.
# Under a second: each skips before reading anything.
empty=$(mktemp -d)
SV_SHARED_STEP_DIR=$empty ctest --test-dir "$here/build" --output-on-failure -j "$jobs" -L real
rmdir "$empty"

if [ "$sanitize" -eq 1 ]; then
  # -O1 -g1 (line tables for the reports): compiles in ~60 % of -O2 -g's time.
  "$here/scripts/setup.sh" "$here/build-asan" -DSV_SANITIZE=ON -DSV_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
  # The sanitizer pass runs the same suites (the stress label is run on request: ctest -L stress;
  # freecad, python, batch: they load the module into an interpreter that is not instrumented).
  LSAN_OPTIONS=suppressions=$here/scripts/lsan.supp:print_suppressions=0 ASAN_OPTIONS=abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$here/build-asan" --output-on-failure -j "$jobs" -LE "stress|sweep|bench|real|slow|freecad|python|batch"
fi

if [ "$fuzz" -eq 1 ]; then
  # Bounded fuzzing (tests/fuzz/README.md): new inputs collect in build-fuzz/corpus, the seeds
  # are the repository's; a crash fails the run and leaves crash-* in build-fuzz.
  "$here/scripts/setup.sh" "$here/build-fuzz" -DSV_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
  seconds=${SV_FUZZ_SECONDS:-30}
  # target:seeds:seconds per input:leak check (off for STEP reading: a crash inside
  # OpenCASCADE is turned into an error by longjmp, leaking what its frames held).
  for t in solver:solver:20:1 step_read:step:60:0; do
    IFS=: read -r target seeds limit leaks <<<"$t"
    mkdir -p "$here/build-fuzz/corpus/$seeds"
    log="$here/build-fuzz/fuzz_$target.log"
    if ! (cd "$here/build-fuzz" && ASAN_OPTIONS=detect_leaks=$leaks LSAN_OPTIONS=suppressions=$here/scripts/lsan.supp:print_suppressions=0 \
      "$here/build-fuzz/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout="$limit" -detect_leaks="$leaks" -rss_limit_mb=4096 \
      -print_final_stats=1 "$here/build-fuzz/corpus/$seeds" "$here/tests/fuzz/corpus/$seeds" >"$log" 2>&1); then
      tail -n 60 "$log"
      echo "test.sh: fuzz_$target failed (log $log, input build-fuzz/crash-* or timeout-*)" >&2
      exit 1
    fi
    grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|Done)" "$log" | sed "s/^/fuzz_$target: /"
  done
fi

if [ "$stress" -eq 1 ]; then
  # Seeded random faces against the dense oracle (1,000 by default: issue 4's acceptance),
  # extreme weights and high degrees, and the determinism check (Release build); about 1.5 to
  # 2.5 minutes on 2 cores.
  SV_RANDOM_FACES=${SV_STRESS_FACES:-1000} ctest --test-dir "$here/build" --output-on-failure -j "$jobs" -L stress
fi
echo "test.sh: all tests passed"
