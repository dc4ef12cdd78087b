#!/usr/bin/env bash
# Paper Fig. 3 / Table A.5: the ten methods (Ours TD auto / fixed, Ours LP, DT and AT on mixed- and
# single-difficulty data, BC w/ expert data, RL and curriculum RL oracles) on Goal Maze, Watermaze
# and Irreversible Path, and their average. Each task is one run of the maze experiment runner
# (`cec experiment scripts/reproduce/maze/<task>_<scale>.yaml`): PPO source agents, CEC and the
# baselines trained on their data, 20 evaluation runs each; then `cec report --paper main`.
DESCRIPTION="Main results (paper Fig. 3 / Table A.5) on the re-created maze tasks."
source "$(dirname "$0")/lib.sh"
parse_args "$@"
# The methods are each task's config's (methods: [all]); a row a task does not train is left empty
# in the table.
for task in "${MAZE_TASKS[@]}"; do maze_experiment "$task"; done
report main $(maze_evals "${MAIN_KEYS[@]}")
