#!/usr/bin/env bash
# The factor study of docs/science.md: the positive control of cross-episodic memory (the exploring
# demonstrator, occluded view; scripts/reproduce/maze/positive_control.yaml) in cells that change
# one factor each, Ours (LP) against its ablation on the same data and seeds:
#   rooms4_kept    every test run on one maze (the positive control itself)
#   rooms4_prompt  the same trained runs, each test run opened by one demonstrator episode
#   rooms4_fresh   a new maze every episode, in the data and at test: memory cannot pay (negative control)
#   rooms3_kept    a smaller maze (3 rooms): shorter paths, less for memory to win
# Prints each cell's paired differences at the end. The cpu scale is about 33 minutes per trained
# cell (3 seeds) on the 2-core machine; the prompt cell only evaluates.
DESCRIPTION="The positive control and its factor cells (docs/science.md); paper scale: not defined."
source "$(dirname "$0")/lib.sh"
parse_args "$@"
[ "$SCALE" != paper ] || { echo "$0: the factor study has a cpu and a smoke scale only" >&2; exit 2; }
CONFIG=$REPO/scripts/reproduce/maze/positive_control.yaml
SIZE=()
[ "$SCALE" = smoke ] && SIZE=("${SMOKE_POSITIVE_CONTROL[@]}")

cell() {
  local name=$1
  shift
  echo "== $(basename "$0"): $name ($SCALE scale) -> $OUT/factors/$name"
  "$CEC" experiment "$CONFIG" out="$OUT/factors/$name" "${SIZE[@]}" "$@"
}

cell rooms4_kept
# The prompt cell reuses the trained runs of rooms4_kept (copied once; its evaluations are its own).
if [ ! -d "$OUT/factors/rooms4_prompt" ]; then
  mkdir -p "$OUT/factors/rooms4_prompt"
  for seed in "$OUT"/factors/rooms4_kept/seed_*; do
    mkdir -p "$OUT/factors/rooms4_prompt/$(basename "$seed")"
    for run in "$seed"/explorer_lp "$seed"/cec_*; do cp -r "$run" "$OUT/factors/rooms4_prompt/$(basename "$seed")/"; done
  done
fi
cell rooms4_prompt eval.prompt_episodes=1
cell rooms4_fresh env.world_episodes=1 explorer.keep_world=false
cell rooms3_kept test_difficulty=3

echo
echo "Factor study: Ours (LP) minus its ablation, paired over seeds (points; score, plain success)"
for name in rooms4_kept rooms4_prompt rooms4_fresh rooms3_kept; do
  echo "-- $name"
  grep -F "| Ours (LP) − Ours (LP) w/o cross-episodic attention" "$OUT/factors/$name/report.md"
done
echo "factors.sh: done in $(( ($(date +%s) - START) / 60 )) min"
