#!/usr/bin/env bash
# Paper Table 2: Ours (the expertise curriculum: worse -> okay -> better operators) against BC-RNN,
# BCQ and CQL on Lift and Can with Multi-Human-style demonstrations. Our demos come from
# `cec collect demos` (six scripted operators of three proficiencies on our MuJoCo Lift and Can,
# docs/manipulation.md), not RoboMimic's human operators. Low-dim observations at the smoke and cpu
# scales, the cameras at the paper scale. Every checkpoint is evaluated and the best by plain
# success is reported (robomimic's rule): Lift 5 runs x 10 episodes, Can 10 x 5. Every method is
# trained and evaluated once per training seed (--seeds, default 0,1,2; lib.sh manip_seed).
DESCRIPTION="RoboMimic MH (paper Table 2) on the project's MuJoCo Lift and Can."
source "$(dirname "$0")/lib.sh"
parse_args "$@"
for task in "${MANIP_TASKS[@]}"; do
  manip_task "$task"
  for seed in "${SEEDS[@]}"; do
    manip_seed "$seed"
    train_run "${task}_cec" "train_${task}_mh$IMG.yaml" "$SRC"
    for m in bc_rnn bcq cql; do train_run "${task}_$m" "train_${m}_${task}$IMG.yaml" "$SRC"; done
    eval_run "eval_${task}_cec" "${task}_cec" "eval_$task.yaml" "Ours" "${EVAL_EXTRA[@]}"
    # BC-RNN acts with its most likely mode's mean (docs/baselines.md: gmm_eval=mode).
    eval_run "eval_${task}_bc_rnn" "${task}_bc_rnn" "eval_$task.yaml" "BC-RNN" gmm_eval=mode "${EVAL_EXTRA[@]}"
    eval_run "eval_${task}_bcq" "${task}_bcq" "eval_$task.yaml" "BCQ" "${EVAL_EXTRA[@]}"
    eval_run "eval_${task}_cql" "${task}_cql" "eval_$task.yaml" "CQL" "${EVAL_EXTRA[@]}"
  done
done
report robomimic $(manip_evals eval_{lift,can}_{cec,bc_rnn,bcq,cql})
