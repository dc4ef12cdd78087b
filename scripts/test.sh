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
ctest --test-dir build --output-on-failure -j 2 "$@"
