#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs the whole Catch2 suite with CTest.
# Usage: scripts/test.sh [ctest args...]   (for example: scripts/test.sh -R models)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
export CEC_THREADS=1
ctest --test-dir build --output-on-failure -j 2 "$@"
