#!/usr/bin/env bash
# Long-run safety (docs/reliability.md): a training and a PPO collection killed (SIGKILL) at random
# moments KILLS times each, resumed every time, must end with the same parameters and the same
# episode store as the same runs left alone; then a full disk (a 1 MiB tmpfs, root only) must stop
# a training with a clear error and leave its last checkpoint loadable.
#   scripts/killloop.sh [--kills N] [--out DIR] [--cec BIN] [--seed S]
set -uo pipefail
cd "$(dirname "$0")/.."

KILLS=20 OUT=runs/killloop CEC=build/cec SEED=1
while (($#)); do
  case "$1" in
    --kills) KILLS=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --cec) CEC=$2; shift 2 ;;
    --seed) SEED=$2; shift 2 ;;
    *) echo "killloop.sh: unknown argument '$1' (--kills N --out DIR --cec BIN --seed S)" >&2; exit 2 ;;
  esac
done
[ -x "$CEC" ] || { echo "killloop.sh: no cec binary at $CEC (build first, or --cec BIN)" >&2; exit 2; }
export CEC_THREADS=1
RANDOM=$SEED
rm -rf "$OUT" && mkdir -p "$OUT"
T0=$(date +%s)
fail=0

# Runs "$@" (a command that resumes) KILLS times, each killed after a random 0.3-3.0 s, then
# once to completion. Prints how many of the kills hit a running process.
kill_loop() {
  local log=$1; shift
  local hits=0
  for ((i = 1; i <= KILLS; i++)); do
    "$@" >> "$log" 2>&1 &
    local pid=$!
    local ms=$((300 + RANDOM % 2700))
    sleep "$(printf '%d.%03d' $((ms / 1000)) $((ms % 1000)))"
    if kill -9 "$pid" 2> /dev/null; then hits=$((hits + 1)); fi
    wait "$pid" 2> /dev/null
  done
  "$@" >> "$log" 2>&1 || { echo "  the final resumed run failed (see $log)"; return 1; }
  echo "  $hits of $KILLS kills hit a running process"
}

echo "== training: scripts/configs/train_synthetic.yaml, 600 steps, a checkpoint every 25"
TRAIN=(train scripts/configs/train_synthetic.yaml runs_dir="$OUT" train.steps=600 train.checkpoint_every=25
       train.log_every=5)
"$CEC" "${TRAIN[@]}" name=alone > "$OUT/alone.log" 2>&1 || { echo "  uninterrupted run failed"; exit 1; }
kill_loop "$OUT/killed.log" "$CEC" "${TRAIN[@]}" name=killed --resume || fail=1
a=$("$CEC" checkpoint info "$OUT/alone" | grep -o '"checksum": "[0-9a-f]*"')
k=$("$CEC" checkpoint info "$OUT/killed" | grep -o '"checksum": "[0-9a-f]*"')
echo "  uninterrupted: $a; killed and resumed: $k"
if [ "$a" = "$k" ] && [ -n "$a" ]; then echo "  training: same final parameters"; else echo "  training: DIFFERENT"; fail=1; fi
# metrics.csv: the loss of every logged step is the uninterrupted run's (rows after a kill are
# rewritten from the checkpoint on, never duplicated).
if cmp -s <(cut -d, -f1,2 "$OUT/alone/metrics.csv") <(cut -d, -f1,2 "$OUT/killed/metrics.csv"); then
  echo "  training: same metrics.csv steps and losses ($(($(wc -l < "$OUT/alone/metrics.csv") - 1)) rows)"
else
  echo "  training: metrics.csv DIFFERS"; fail=1
fi

echo "== PPO collection: scripts/configs/ppo_goal_maze_cpu.yaml, 16384 frames, horizon 50, a checkpoint every 4 updates"
PPO=(collect ppo scripts/configs/ppo_goal_maze_cpu.yaml total_frames=16384 num_envs=8 rollout=32 checkpoint_every=4
     env.horizon=50)
"$CEC" "${PPO[@]}" --out "$OUT/ppo_alone" > "$OUT/ppo_alone.log" 2>&1 || { echo "  uninterrupted PPO failed"; exit 1; }
kill_loop "$OUT/ppo_killed.log" "$CEC" "${PPO[@]}" --out "$OUT/ppo_killed" --resume || fail=1
# The same files, and the same HDF5 content by HDF5's own h5diff (the bytes differ: HDF5 stamps
# each object with its creation time); other files byte for byte.
same=1
if ! diff <(ls "$OUT/ppo_alone/episodes") <(ls "$OUT/ppo_killed/episodes") > /dev/null; then same=0; fi
for f in "$OUT/ppo_alone/episodes"/*; do
  g="$OUT/ppo_killed/episodes/$(basename "$f")"
  case "$f" in
    *.h5) h5diff -q "$f" "$g" > /dev/null 2>&1 || { echo "  differs: $(basename "$f")"; same=0; } ;;
    *) cmp -s "$f" "$g" || { echo "  differs: $(basename "$f")"; same=0; } ;;
  esac
done
if ((same)); then
  echo "  PPO: same episode store ($(ls "$OUT/ppo_alone/episodes" | wc -l) files; .h5 content equal by h5diff)"
else
  echo "  PPO: episode stores DIFFER"; fail=1
fi
"$CEC" dataset info "$OUT/ppo_alone/episodes" 2>&1 | head -2 | sed 's/^/  alone:  /'
"$CEC" dataset info "$OUT/ppo_killed/episodes" 2>&1 | head -2 | sed 's/^/  killed: /'
if cmp -s "$OUT/ppo_alone/policy_final.pt" "$OUT/ppo_killed/policy_final.pt"; then
  echo "  PPO: byte-identical policy_final.pt"
else
  echo "  PPO: policy_final.pt DIFFERS"; fail=1
fi

echo "== disk full: a 1 MiB tmpfs"
if [ "$(id -u)" -eq 0 ] && mkdir -p "$OUT/tmpfs" && mount -t tmpfs -o size=1m tmpfs "$OUT/tmpfs" 2> /dev/null; then
  "$CEC" train scripts/configs/train_synthetic.yaml runs_dir="$OUT/tmpfs" name=full train.steps=200 \
    train.checkpoint_every=10 > "$OUT/full.log" 2>&1
  code=$?
  echo "  exit status $code; $(grep 'error' "$OUT/full.log" | head -1)"
  echo "  left: $(ls "$OUT/tmpfs/full/checkpoints" | tr '\n' ' ')"
  "$CEC" checkpoint info "$OUT/tmpfs/full" | sed 's/^/  loadable: /' || fail=1
  if [ "$code" -eq 0 ] || ls "$OUT/tmpfs/full/checkpoints" | grep -q tmp; then fail=1; fi
  umount "$OUT/tmpfs"
else
  echo "  skipped (needs root to mount a tmpfs); the test suite covers a file-size limit (ulimit -f)"
fi

echo "== killloop.sh: $( ((fail)) && echo FAILED || echo passed ) in $(($(date +%s) - T0)) s (kills $KILLS, seed $SEED)"
exit $fail
