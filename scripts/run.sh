#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the quickstart experiment (a small
# end-to-end CEC experiment on the goal maze at CPU scale; no downloads).
# Usage: scripts/run.sh [cec quickstart flags...]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
exec build/cec quickstart "$@"
