#!/usr/bin/env bash
# Paper Fig. 4 / Table A.6: the trained maze agents on changed envs: Goal Maze with closed doors
# (obstructed_goal_maze), Irreversible Path at difficulty 1.0 (trained up to 0.7, tested at 0.9),
# and each task with twice the training action repeat. Reuses what main_results.sh trained in the
# same --out (trains it first otherwise); rows as the paper's: Ours (TD) with fixed sequencing,
# Ours (LP), DT / AT (MD, SD), BC w/ expert data, the oracles.
DESCRIPTION="Generalisation (paper Fig. 4 / Table A.6) on the re-created maze tasks."
source "$(dirname "$0")/lib.sh"
parse_args "$@"
AR=$(probe_action_repeat)
METHODS="methods=[td_fixed,lp,dt_md,dt_sd,at_md,at_sd,bc_expert,rl_oracle,curriculum_rl_oracle]"
maze_experiment goal_maze "$METHODS" main_evaluation=false \
  "generalisation=[{setting: Goal Maze (obstructed), task: obstructed_goal_maze}, {setting: Goal Maze (action repeat 2), action_repeat: $AR}]"
maze_experiment watermaze "$METHODS" main_evaluation=false \
  "generalisation=[{setting: Watermaze (action repeat 2), action_repeat: $AR}]"
maze_experiment irreversible_path "$METHODS" main_evaluation=false \
  "generalisation=[{setting: Irreversible Path (difficulty 1.0), test_difficulty: 1.0}, {setting: Irreversible Path (action repeat 2), action_repeat: $AR}]"
report generalisation "$OUT"/maze/goal_maze/seed_*/eval_goal_maze_obstructed_* "$OUT"/maze/*/seed_*/eval_*_action_repeat_2_* \
  "$OUT"/maze/irreversible_path/seed_*/eval_irreversible_path_difficulty_1_0_*
