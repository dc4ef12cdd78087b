#!/usr/bin/env bash
# One round of DAgger (Ross, Gordon and Bagnell 2011) on the positive control of cross-episodic
# memory (docs/science.md, scripts/reproduce/maze/positive_control.yaml): does imitation on the
# policy's OWN states make memory across episodes pay where it must?
#
# Round 0 is the positive control as the maze runner trains it (Ours (LP) and its ablation on the
# exploring demonstrator's worlds; the folder factors.sh's rooms4_kept cell uses, or --from DIR).
# Then, per training seed and for each of the two models:
#   1. record: the round-0 model plays `WORLDS` new worlds of K episodes each (K = the training
#      sequences' episodes per world), deployed as it is evaluated (Ours with its memory kept across
#      a world's episodes, the ablation wiped at every episode), and the exploring demonstrator,
#      its memory kept for the world, labels every state the model visits with its own action
#      (`cec eval --record`);
#   2. train: the same config, seed and budget as round 0, from scratch, on the demonstrator's
#      worlds and the model's own labelled worlds together (DAgger's aggregate);
#   3. evaluate as the runner evaluates the positive control (scripts/configs/eval_positive_control.yaml,
#      eval.seed = 12345 + 1000 * seed: the same test mazes as round 0).
# Both rounds are also evaluated on runs as long as the training sequences (500 new worlds of K
# episodes, eval.seed = 950000 + 1000 * seed; the column "Goal Maze, runs of K episodes"): the
# protocol's runs of 100 episodes outlast the memory the models were trained with.
# Prints `cec report` of both rounds with the paired differences over the seeds, and the success by
# episode of the short runs.
# --variant no_prev_action: round 1 trained without the previous-action input
# (policy.use_prev_action false, both models): in the recorded worlds the previous-action input is
# the demonstrator's label at the previous state, which differs from the action the policy executed
# there at about half of the steps. Its round 1 goes to OUT/dagger_no_prev_action; the recordings and
# round 0's evaluations in OUT/dagger are shared.
# cpu scale: about 25 minutes per seed on the 2-core machine beside nothing (the two models of a
# seed side by side, one thread each), after round 0.
DESCRIPTION="One DAgger round on the positive control (docs/science.md); --from DIR: round 0's folder
           (a 'cec experiment scripts/reproduce/maze/positive_control.yaml' out folder) instead of
           OUT/factors/rooms4_kept; --variant no_prev_action: round 1 without the previous-action
           input; paper scale: not defined."
FROM=""
VARIANT=""
ARGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --from) FROM="${2:?--from needs a folder}"; shift 2 ;;
    --variant) VARIANT="${2:?--variant needs a name}"; shift 2 ;;
    *) ARGS+=("$1"); shift ;;
  esac
done
source "$(dirname "$0")/lib.sh"
parse_args "${ARGS[@]}"
[ "$SCALE" != paper ] || { echo "$0: DAgger on the positive control has a cpu and a smoke scale only" >&2; exit 2; }
CONFIG=$REPO/scripts/reproduce/maze/positive_control.yaml
EVAL=$REPO/scripts/configs/eval_positive_control.yaml
SIZE=() EVAL_SIZE=() RECORD_SIZE=() WORLDS=1000 K=9 BATCH=50 SHORT_RUNS=500
if [ "$SCALE" = smoke ]; then
  SIZE=("${SMOKE_POSITIVE_CONTROL[@]}")
  RECORD_SIZE=(env.horizon=16)
  EVAL_SIZE=(env.horizon=16 eval.runs=2 eval.batch=2 eval.sequencing.test_episodes=4)
  WORLDS=4 K=3 BATCH=2 SHORT_RUNS=2
fi
[ -n "$SEEDS_ARG" ] && SIZE+=("seeds=[$SEEDS_ARG]")
# Round 1's training overrides, row labels and folder, by variant.
ROUND1=() LABEL1="Ours (LP), DAgger" VOUT=$OUT/dagger
case "$VARIANT" in
  "") ;;
  no_prev_action) ROUND1=(policy.use_prev_action=false) LABEL1="Ours (LP), DAgger, no previous action" VOUT=$OUT/dagger_$VARIANT ;;
  *) echo "$0: --variant: expected no_prev_action, found '$VARIANT'" >&2; exit 2 ;;
esac

if [ -z "$FROM" ]; then
  FROM=$OUT/factors/rooms4_kept
  echo "== $(basename "$0"): round 0, the positive control ($SCALE scale) -> $FROM"
  "$CEC" experiment "$CONFIG" out="$FROM" "${SIZE[@]}"
fi
FROM=$(cd "$FROM" && pwd)

# model RUN WIPED: record into D, then train round 1 of round 0's RUN in D1 (one thread, beside the other).
model() {
  local run=$1 wiped=$2
  local dir="$D/dagger_$run"
  local store="$dir/episodes"
  if [ ! -f "$dir/recorded" ]; then
    echo "== $(basename "$0"): recording $run's own states, labelled by the demonstrator (seed $s) -> $store"
    rm -rf "$store"
    CEC_THREADS=1 "$CEC" eval "$EVAL" --checkpoint "$R/$run" --record "$store" name="dagger_$run" runs_dir="$D" \
      reset_each_episode="$wiped" label="$run round 0 on its DAgger worlds" training_seed="$s" tensorboard=false \
      eval.runs="$WORLDS" eval.batch="$BATCH" eval.threads=1 eval.seed=$((900000 + 1000 * s)) \
      eval.sequencing.test_episodes="$K" "${RECORD_SIZE[@]}" > "$dir.log"
    touch "$dir/recorded"
  fi
  echo "== $(basename "$0"): training ${run}_dagger on the demonstrator's and its own worlds (seed $s)"
  CEC_THREADS=1 "$CEC" train "$R/$run/config.yaml" name="${run}_dagger" runs_dir="$D1" \
    "data.curriculum.levels=[{name: explorer worlds and DAgger worlds, sources: [explorer_lp/episodes, $store], difficulties: [4], order: file}]" \
    "${ROUND1[@]}" --resume >> "$D1/${run}_dagger.log"
}

# evaluate DIR NAME RUN WIPED LABEL: the positive control's evaluation of RUN (a run folder) into
# DIR/NAME, and on short runs into DIR/NAME_short.
SHORT="Goal Maze, runs of $K episodes"
evaluate() {
  local into=$1
  shift
  "$CEC" eval "$EVAL" --checkpoint "$2" name="$1" runs_dir="$into" reset_each_episode="$3" label="$4" \
    training_seed="$s" eval.seed=$((12345 + 1000 * s)) "${EVAL_SIZE[@]}" | tail -n 1
  "$CEC" eval "$EVAL" --checkpoint "$2" name="$1_short" runs_dir="$into" reset_each_episode="$3" label="$4" \
    training_seed="$s" setting="$SHORT" eval.seed=$((950000 + 1000 * s)) eval.runs="$SHORT_RUNS" eval.batch="$BATCH" \
    eval.sequencing.test_episodes="$K" "${RECORD_SIZE[@]}" | tail -n 1
}

EVALS=()
for s in "${SEEDS[@]}"; do
  R=$FROM/seed_$s
  D=$OUT/dagger/seed_$s D1=$VOUT/seed_$s
  for run in cec_lp cec_lp_no_cross_episodic; do
    [ -d "$R/$run/checkpoints" ] || { echo "$0: no round-0 run $R/$run (seed $s not trained?)" >&2; exit 2; }
  done
  mkdir -p "$D" "$D1"
  D=$(cd "$D" && pwd)  # the curriculum reads the recorded store by its absolute path
  model cec_lp false &
  first=$!
  model cec_lp_no_cross_episodic true &
  second=$!
  wait "$first" || { echo "$0: seed $s: cec_lp's DAgger round failed (logs in $D, $D1)" >&2; exit 1; }
  wait "$second" || { echo "$0: seed $s: cec_lp_no_cross_episodic's DAgger round failed (logs in $D, $D1)" >&2; exit 1; }
  echo "== $(basename "$0"): evaluating rounds 0 and 1 (seed $s)"
  for round in 0 1; do
    # Round 0 is evaluated into the shared folder (a variant's run reuses it), round 1 into its own.
    if [ $round = 0 ]; then dir=$R into=$D suffix="" label="Ours (LP)"; else dir=$D1 into=$D1 suffix=_dagger label=$LABEL1; fi
    evaluate "$into" "eval_r${round}_lp" "$dir/cec_lp$suffix" false "$label"
    evaluate "$into" "eval_r${round}_lp_no_cross" "$dir/cec_lp_no_cross_episodic$suffix" true "$label w/o cross-episodic attention"
    evaluate "$into" "eval_r${round}_lp_no_cross_kept" "$dir/cec_lp_no_cross_episodic$suffix" false \
      "$label w/o cross-episodic attention, memory kept"
    evaluate "$into" "eval_r${round}_lp_wiped" "$dir/cec_lp$suffix" true "$label, memory wiped at every episode start (diagnostic)"
  done
  EVALS+=("$D"/eval_r0_* "$D1"/eval_r1_*)
done

echo
echo "== $(basename "$0"): round 0 ($FROM) and round 1 ($VOUT), ${#SEEDS[@]} seed(s)"
"$CEC" report "${EVALS[@]}" --out "$VOUT/report"

# Success by episode of the short runs: mean over seeds of each seed's rate (episodes.csv columns
# run,level,difficulty,episode,test,return,success,length).
echo
echo "| $SHORT: plain success by episode of the run (mean over ${#SEEDS[@]} seed(s)) | $(seq -s ' | ' 1 "$K") |"
echo "|---|$(printf -- '---|%.0s' $(seq 1 "$K"))"
for row in r0_lp r0_lp_no_cross r0_lp_no_cross_kept r0_lp_wiped r1_lp r1_lp_no_cross r1_lp_no_cross_kept r1_lp_wiped; do
  folder=$OUT/dagger
  [ "${row:0:2}" = r1 ] && folder=$VOUT
  label=$(sed -n 's/.*"method": "\([^"]*\)".*/\1/p' "$folder/seed_${SEEDS[0]}/eval_${row}_short/summary.json")
  for s in "${SEEDS[@]}"; do awk -v s="$s" -F, 'NR > 1 {print s "," $0}' "$folder/seed_$s/eval_${row}_short/episodes.csv"; done |
    awk -F, -v K="$K" -v label="$label" '
      { n[$1, $5]++; w[$1, $5] += $8; seeds[$1] = 1 }
      END {
        line = "| " label " |"
        for (k = 0; k < K; k++) {
          m = 0; c = 0
          for (s in seeds) if (n[s, k] > 0) { m += w[s, k] / n[s, k]; c++ }
          line = line sprintf(" %.3f |", c ? m / c : 0)
        }
        print line
      }'
done
echo "dagger.sh: done in $(( ($(date +%s) - START) / 60 )) min; results in $VOUT"
