#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs the whole Catch2 suite with CTest.
# Usage: scripts/test.sh [ctest args...]   (for example: scripts/test.sh -R models)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
export CEC_THREADS=1
# The runtime variables every cec binary re-executes itself to set (cec/core/runtime.cpp: passive
# OpenMP wait, the OpenBLAS and ATen kernel pins), set once here as `cec version` reports them, so
# that each of the ~400 test processes starts once instead of twice (0.5 s of LibTorch start-up).
while read -r kv; do
  case "$kv" in *"=(unset)") ;; *=*) export "$kv" ;; esac
done < <(build/cec version | sed -n 's/^runtime: //p' | tr ' ' '\n')
# Skipped checks (tests/skip.h) are logged here: listed at the end, and a skipped cross-check whose
# tool setup.sh installs fails the command (CEC_ALLOW_SETUP_SKIPS=1 lets it pass, for machines
# without those packages).
export CEC_SKIP_LOG="$PWD/build/tests/skipped.log"
rm -f "$CEC_SKIP_LOG"
status=0
ctest --test-dir build --output-on-failure -j 2 "$@" || status=$?
if [ -s "$CEC_SKIP_LOG" ]; then
  echo "$(wc -l < "$CEC_SKIP_LOG") checks skipped:"
  sed 's/^/  /' "$CEC_SKIP_LOG"
  if grep -q '^setup' "$CEC_SKIP_LOG" && [ "${CEC_ALLOW_SETUP_SKIPS:-0}" != "1" ]; then
    echo "test.sh: a cross-check that scripts/setup.sh provides for was skipped (see above)" >&2
    [ "$status" -ne 0 ] || status=1
  fi
else
  echo "0 checks skipped"
fi
exit "$status"
