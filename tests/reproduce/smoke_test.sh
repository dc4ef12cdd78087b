#!/usr/bin/env bash
# The reproduction scripts at --scale smoke, in the order a user runs them, into one folder (the
# later scripts reuse what the earlier ones trained, as they do at the cpu scale): every stage of
# every script runs, each prints its paper table, and a second run of a script resumes instead of
# redoing its work. Registered in ctest as reproduce:smoke. Usage: smoke_test.sh CEC_BINARY
set -euo pipefail
CEC=${1:?usage: smoke_test.sh CEC_BINARY}
HERE=$(cd "$(dirname "$0")/../.." && pwd)
OUT=$(mktemp -d /tmp/cec_reproduce_smoke.XXXXXX)
trap 'rm -rf "$OUT"' EXIT
export CEC_THREADS=${CEC_THREADS:-1}
fail() { echo "reproduce smoke: FAILED: $*" >&2; exit 1; }

# expect FILE TEXT...: every TEXT occurs in FILE.
expect() {
  local file=$1
  shift
  [ -s "$file" ] || fail "$file missing or empty"
  for text in "$@"; do grep -qF -- "$text" "$file" || fail "$file lacks '$text'"; done
}

for script in main_results generalisation granularity context_length robomimic_mh ablation factors dagger; do
  start=$(date +%s)
  "$HERE/scripts/reproduce/$script.sh" --scale smoke --out "$OUT" --cec "$CEC" > "$OUT/$script.log" 2>&1 ||
    { tail -30 "$OUT/$script.log" >&2; fail "$script.sh exited non-zero"; }
  echo "reproduce smoke: $script.sh ok ($(( $(date +%s) - start )) s)"
done

R=$OUT/report_main/report.md
expect "$R" "| Goal Maze | Watermaze | Irreversible Path | Average |" "Ours (TD, auto)" "Ours (TD, fixed)" \
  "Ours (LP)" "DT (MD)" "DT (SD)" "AT (MD)" "AT (SD)" "BC w/ expert data" "| RL oracle" "Curriculum RL oracle" \
  "(paper: 54.4)"
expect "$OUT/report_generalisation/report.md" "Goal Maze (obstructed)" "Irreversible Path (difficulty 1.0)" \
  "Goal Maze (action repeat 2)" "Watermaze (action repeat 2)" "Irreversible Path (action repeat 2)" "| Ours (TD) |" \
  "(paper: 39.6)"
expect "$OUT/report_granularity/report.md" "| Fine |" "| Medium |" "| Coarse |"
expect "$OUT/report_context/report.md" "| Context 16 |" "| Context 32 |" "| Context 64 |"
expect "$OUT/report_robomimic/report.md" "| Lift | Can |" "| Ours |" "| BC-RNN |" "| BCQ |" "| CQL |" "(paper: 96.0 ± 1.6)"
expect "$OUT/report_ablation/report.md" "| Ours |" "| Ours w/o cross-episodic attention |" \
  "| Ours w/o cross-episodic attention, memory kept †" "Goal Maze" "Lift" "Can" \
  "(paper: 75.9 ± 12.3)"
for t in main generalisation granularity context robomimic ablation; do
  [ -s "$OUT/report_$t/report.png" ] || fail "report_$t/report.png missing"
done
# A second run resumes: data, checkpoints, the demos and the evaluations of every checkpoint are
# reused, nothing is trained or evaluated again, and the table is the same.
cp "$OUT/report_robomimic/report.md" "$OUT/report_robomimic.first.md"
"$HERE/scripts/reproduce/robomimic_mh.sh" --scale smoke --out "$OUT" --cec "$CEC" > "$OUT/again.log" 2>&1 ||
  { tail -30 "$OUT/again.log" >&2; fail "the second robomimic_mh.sh run exited non-zero"; }
expect "$OUT/again.log" "reusing $OUT/robomimic/data/lift/mh/low_dim.hdf5" "steps 2 -> 2" \
  "eval: reusing $OUT/robomimic/seed_0/eval_lift_cec/step_" "eval: reusing $OUT/robomimic/seed_0/eval_can_cql/step_"
if grep -q "^eval .* runs |" "$OUT/again.log"; then fail "the second robomimic_mh.sh run evaluated again"; fi
cmp -s "$OUT/report_robomimic/report.md" "$OUT/report_robomimic.first.md" || fail "report_robomimic differs after reuse"
# Evaluations are reused too, unless what they read changed: a newer RL oracle file is evaluated again.
touch "$OUT/maze/goal_maze/seed_0/ppo_lp/policy_final.pt"
cp "$OUT/report_main/report.md" "$OUT/report_main.first.md"
"$HERE/scripts/reproduce/main_results.sh" --scale smoke --out "$OUT" --cec "$CEC" > "$OUT/again2.log" 2>&1 ||
  { tail -30 "$OUT/again2.log" >&2; fail "the second main_results.sh run exited non-zero"; }
S0=seed_0
expect "$OUT/again2.log" "experiment: reusing $OUT/maze/goal_maze/$S0/ppo_lp" \
  "experiment: reusing $OUT/maze/irreversible_path/$S0/at_sd" "experiment: reusing $OUT/maze/goal_maze/$S0/eval_td_auto" \
  "experiment: reusing $OUT/maze/irreversible_path/$S0/eval_at_sd"
if grep -qF "experiment: reusing $OUT/maze/goal_maze/$S0/eval_rl_oracle" "$OUT/again2.log"; then
  fail "eval_rl_oracle reused although its policy file changed"
fi
expect "$OUT/again2.log" "eval RL oracle"
cmp -s "$OUT/report_main/report.md" "$OUT/report_main.first.md" || fail "report_main differs after reusing the evaluations"
# The factor study: every cell's report and the summary of paired differences; the prompt cell
# reuses the positive control's trained runs.
expect "$OUT/factors.log" "Factor study: Ours (LP) minus its ablation" "-- rooms4_fresh" "-- rooms3_kept" \
  "| Ours (LP) − Ours (LP) w/o cross-episodic attention |"
expect "$OUT/factors/rooms4_prompt/report.md" "Demonstration prompt: every test run starts with 1"
expect "$OUT/factors.log" "experiment: reusing $OUT/factors/rooms4_prompt/seed_0/cec_lp"
# DAgger on the positive control: round 0 is the factor study's rooms4_kept; each model's own
# worlds (4 worlds of 3 episodes) recorded with the demonstrator's labels and trained on beside the
# demonstrator's, both rounds evaluated on the protocol's runs and on short ones.
"$CEC" dataset info "$OUT/dagger/seed_0/dagger_cec_lp_no_cross_episodic/episodes" > "$OUT/dagger_store.txt"
expect "$OUT/dagger_store.txt" "12 episodes"
expect "$OUT/dagger/seed_0/cec_lp_dagger/config.yaml" "explorer_lp/episodes" "$OUT/dagger/seed_0/dagger_cec_lp/episodes"
expect "$OUT/dagger.log" "== dagger.sh: round 0 ($OUT/factors/rooms4_kept)" "| Ours (LP), DAgger |" \
  "| Ours (LP), DAgger w/o cross-episodic attention |" "| Method | Goal Maze | Goal Maze, runs of 3 episodes |" \
  "| Goal Maze, runs of 3 episodes: plain success by episode of the run (mean over 1 seed(s)) | 1 | 2 | 3 |"
# The variant trains round 1 without the previous-action input, from the same recordings, and
# reuses round 0's evaluations (their summaries are not written again).
before=$(stat -c %Y.%y "$OUT/dagger/seed_0/eval_r0_lp/summary.json")
"$HERE/scripts/reproduce/dagger.sh" --scale smoke --out "$OUT" --cec "$CEC" --variant no_prev_action > "$OUT/dagger_variant.log" 2>&1 ||
  { tail -30 "$OUT/dagger_variant.log" >&2; fail "dagger.sh --variant no_prev_action exited non-zero"; }
expect "$OUT/dagger_no_prev_action/seed_0/cec_lp_dagger/config.yaml" "use_prev_action: false" \
  "$OUT/dagger/seed_0/dagger_cec_lp/episodes"
expect "$OUT/dagger_variant.log" "| Ours (LP), DAgger, no previous action w/o cross-episodic attention |"
[ "$(stat -c %Y.%y "$OUT/dagger/seed_0/eval_r0_lp/summary.json")" = "$before" ] || fail "the variant evaluated round 0 again"
if grep -q "recording cec_lp" "$OUT/dagger_variant.log"; then fail "the variant recorded again"; fi
if "$HERE/scripts/reproduce/dagger.sh" --scale smoke --out "$OUT" --cec "$CEC" --variant nope > "$OUT/bad_variant.log" 2>&1; then
  fail "--variant nope accepted"
fi
expect "$OUT/bad_variant.log" "--variant: expected no_prev_action, found 'nope'"
# A bad scale is a clear error.
if "$HERE/scripts/reproduce/main_results.sh" --scale huge --cec "$CEC" > "$OUT/bad.log" 2>&1; then fail "--scale huge accepted"; fi
expect "$OUT/bad.log" "expected smoke, cpu or paper, found 'huge'"
echo "reproduce smoke: all scripts ok"
