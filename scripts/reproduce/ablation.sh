#!/usr/bin/env bash
# Paper Table 3: the same agents trained on the same curricular data without cross-episodic
# attention (the memory masked at every episode start in training, wiped at every episode start
# in evaluation). Maze: "Ours" is Ours (TD) with fixed sequencing, the main figure's best row, and
# its ablation; both come from the maze experiment (reused from main_results.sh in the same --out).
# Lift / Can: the expertise-curriculum agent of robomimic_mh.sh and its ablation. The ablation is
# evaluated under both protocols: memory wiped at every test episode (trained as tested, the
# paper's row) and memory kept across the run (deployed exactly like CEC, "..., memory kept").
DESCRIPTION="Cross-episodic attention ablation (paper Table 3) on the re-created maze tasks and MuJoCo Lift/Can."
source "$(dirname "$0")/lib.sh"
parse_args "$@"
for task in "${MAZE_TASKS[@]}"; do maze_experiment "$task" methods=[td_fixed,td_no_cross,td_no_cross_kept]; done
for task in "${MANIP_TASKS[@]}"; do
  manip_task "$task"
  for seed in "${SEEDS[@]}"; do
    manip_seed "$seed"
    train_run "${task}_cec" "train_${task}_mh$IMG.yaml" "$SRC"
    train_run "${task}_cec_no_cross" "train_${task}_mh$IMG.yaml" "$SRC" train.cross_episodic=false
    eval_run "eval_${task}_cec" "${task}_cec" "eval_$task.yaml" "Ours" "${EVAL_EXTRA[@]}"
    eval_run "eval_${task}_cec_no_cross" "${task}_cec_no_cross" "eval_$task.yaml" \
      "Ours w/o cross-episodic attention" reset_each_episode=true "${EVAL_EXTRA[@]}"
    eval_run "eval_${task}_cec_no_cross_kept" "${task}_cec_no_cross" "eval_$task.yaml" \
      "Ours w/o cross-episodic attention, memory kept" "${EVAL_EXTRA[@]}"
  done
done
report ablation $(maze_evals td_fixed td_no_cross td_no_cross_kept) \
  $(manip_evals eval_{lift,can}_{cec,cec_no_cross,cec_no_cross_kept}) -- \
  --rename "Ours (TD, fixed)=Ours" --rename "Ours (TD) w/o cross-episodic attention=Ours w/o cross-episodic attention" \
  --rename "Ours (TD) w/o cross-episodic attention, memory kept=Ours w/o cross-episodic attention, memory kept"
