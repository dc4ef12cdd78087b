#!/usr/bin/env bash
# Paper Fig. 5 / Table A.7: task-difficulty curricula of decreasing granularity with the same amount
# of data, relative to the finest. The paper's definitions (appendix): Goal Maze fine 5->10->15,
# medium 5->10, coarse 5->15; Watermaze 150->300->450, 150->300, 150->450; Irreversible Path
# .1->.3->.5->.7, .1->.5->.7, .1->.3->.5. At the cpu and smoke scales Goal Maze's ladder is 2->3
# (the quickstart's), so it has fine and medium (2 only) and no coarse. Fine is "Ours (TD)" itself
# (reused from main_results.sh in the same --out), evaluated with fixed sequencing like the others.
DESCRIPTION="Curriculum granularity (paper Fig. 5 / Table A.7) on the re-created maze tasks."
source "$(dirname "$0")/lib.sh"
parse_args "$@"
case "$SCALE" in smoke) PER=6 ;; cpu) PER=300 ;; paper) PER=100 ;; esac
if [ "$SCALE" = paper ]; then
  GM="[{row: Fine}, {row: Medium, levels: [5, 10], episodes_per_level: $((PER * 3 / 2))}, {row: Coarse, levels: [5, 15], episodes_per_level: $((PER * 3 / 2))}]"
else
  GM="[{row: Fine}, {row: Medium, levels: [2], episodes_per_level: $((PER * 2))}]"
fi
WM="[{row: Fine}, {row: Medium, levels: [150, 300], episodes_per_level: $((PER * 3 / 2))}, {row: Coarse, levels: [150, 450], episodes_per_level: $((PER * 3 / 2))}]"
IP="[{row: Fine}, {row: Medium, levels: [0.1, 0.5, 0.7], episodes_per_level: $((PER * 4 / 3))}, {row: Coarse, levels: [0.1, 0.3, 0.5], episodes_per_level: $((PER * 4 / 3))}]"
maze_experiment goal_maze methods=[] "td_variants=$GM"
maze_experiment watermaze methods=[] "td_variants=$WM"
maze_experiment irreversible_path methods=[] "td_variants=$IP"
report granularity "$OUT"/maze/*/seed_*/eval_cec_td_fixed "$OUT"/maze/*/seed_*/eval_cec_td_medium_fixed "$OUT"/maze/*/seed_*/eval_cec_td_coarse_fixed
