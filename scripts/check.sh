#!/usr/bin/env bash
# The Catch2 test binaries under a sanitizer, in a build folder of their own (docs/reliability.md).
#   scripts/check.sh --sanitize address,undefined [--targets "test_core test_io"] [--jobs N]
#   scripts/check.sh --sanitize thread [--targets "test_core test_data"] [--no-cli]
# Builds build-<sanitizers>/ (RelWithDebInfo, -fno-omit-frame-pointer, errors fatal), runs every
# selected test binary with the sanitizer's reports on and prints, per binary, its test cases and
# the number of sanitizer reports; exits non-zero on any report or test failure. Without --targets
# every test binary is built and run (address,undefined: the whole suite; thread: the threaded
# units: thread pool, loader, evaluator, vector env, PPO recorder, Transformer-XL steps).
# --no-cli: do not build the sanitized `cec` and `cec-run-policy` binaries (cec needs every library) and skip the test
# cases tagged [cli] (those that run it): a quicker partial check of the libraries' units.
set -uo pipefail
cd "$(dirname "$0")/.."

SANITIZE="" TARGETS="" JOBS=2 CLI="cec cec-run-policy" FILTER=""
while (($#)); do
  case "$1" in
    --sanitize) SANITIZE=$2; shift 2 ;;
    --targets) TARGETS=$2; shift 2 ;;
    --jobs) JOBS=$2; shift 2 ;;
    --no-cli) CLI="" FILTER="~[cli]~[.]"; shift ;;  # (a negated filter alone also selects hidden cases)
    *) echo "check.sh: unknown argument '$1' (--sanitize address,undefined|thread --targets \"...\" --jobs N)" >&2; exit 2 ;;
  esac
done
case "$SANITIZE" in
  address,undefined | undefined,address | address | undefined) ;;
  thread) ;;
  *) echo "check.sh: --sanitize: expected address,undefined or thread, found '$SANITIZE'" >&2; exit 2 ;;
esac
if [ -z "$TARGETS" ]; then
  if [ "$SANITIZE" = thread ]; then
    TARGETS="test_core test_data test_eval test_envs test_rl test_models"
  else
    TARGETS="test_core test_io test_models test_envs test_curricula test_data test_train test_rl test_eval test_export test_baselines test_config test_dist test_experiment test_fuzz"
  fi
fi

BUILD="build-${SANITIZE//,/-}"
# vptr checks need the RTTI of every class, and LibTorch is not built with them: off.
FLAGS="-fsanitize=$SANITIZE -fno-omit-frame-pointer -fno-sanitize-recover=all"
[[ "$SANITIZE" == *undefined* ]] && FLAGS="$FLAGS -fno-sanitize=vptr"
T0=$(date +%s)
mkdir -p "$BUILD"
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$FLAGS" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=$SANITIZE" > "$BUILD/check.cmake.log" 2>&1 ||
  { echo "check.sh: cmake failed (see $BUILD/check.cmake.log)"; exit 1; }
# shellcheck disable=SC2086
ninja -C "$BUILD" -j "$JOBS" $CLI $TARGETS > "$BUILD/check.build.log" 2>&1 ||
  { echo "check.sh: build failed (see $BUILD/check.build.log)"; tail -20 "$BUILD/check.build.log"; exit 1; }
T1=$(date +%s)
echo "check.sh: built $TARGETS with -fsanitize=$SANITIZE in $((T1 - T0)) s ($BUILD/)"

export CEC_THREADS=1
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitizer/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export TSAN_OPTIONS="halt_on_error=0:second_deadlock_stack=1:suppressions=$PWD/scripts/sanitizer/tsan.supp"
status=0
reports_total=0
for t in $TARGETS; do
  bin="$BUILD/tests/$t"
  log="$BUILD/$t.log"
  t2=$(date +%s)
  # Each binary runs from the source folder, as ctest runs it; the CLI tests use $BUILD/cec.
  if [ -n "$FILTER" ]; then "$bin" "$FILTER" > "$log" 2>&1; else "$bin" > "$log" 2>&1; fi
  code=$?
  reports=$(grep -c -E "^(==[0-9]+==ERROR: |WARNING: ThreadSanitizer|SUMMARY: (Address|Leak|Undefined|Thread)Sanitizer)|runtime error:" "$log")
  cases=$(grep -E "^(All tests passed|test cases:)" "$log" | tail -1)
  echo "  $t: exit $code, $cases, sanitizer reports $reports, $(($(date +%s) - t2)) s"
  reports_total=$((reports_total + reports))
  if [ "$code" -ne 0 ] || [ "$reports" -ne 0 ]; then status=1; fi
done
echo "check.sh: -fsanitize=$SANITIZE: $reports_total reports, $( ((status)) && echo FAILED || echo passed ) in $(($(date +%s) - T0)) s"
exit $status
