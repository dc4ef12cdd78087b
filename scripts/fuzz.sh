#!/usr/bin/env bash
# libFuzzer runs of every reader of outside bytes (docs/reliability.md "Fuzzing").
#   scripts/fuzz.sh [--time SECONDS] [--targets "json episode_store ..."] [--jobs N] [--build-only]
# Builds build-fuzz/ with clang (-fsanitize=fuzzer-no-link,address,undefined on all of the
# project's code; the targets link libFuzzer), writes the seed corpora with the product's own
# writers (build/cec: a PPO episode store, RoboMimic demos, a checkpoint and its exported policy;
# the shipped configs; evaluation summaries), then runs each target for SECONDS (default 120) and
# prints its executions, corpus size and findings. A finding (a signal, an exception other than a
# clear input error, a timeout over 10 s, an allocation over 1 GiB or RSS over 2.5 GiB) is written
# to build-fuzz/findings/<target>-*: fix it and copy it to tests/fuzz/findings/<target>/, which
# tests/fuzz/test_fuzz_regressions.cpp replays through the same readers (fuzz/readers.h). Exit status: non-zero when a target found anything.
set -uo pipefail
cd "$(dirname "$0")/.."
REPO=$PWD
TIME=120 JOBS=2 BUILD_ONLY=0
TARGETS="json config overrides episode_store robomimic checkpoint policy"
while (($#)); do
  case "$1" in
    --time) TIME=$2; shift 2 ;;
    --targets) TARGETS=$2; shift 2 ;;
    --jobs) JOBS=$2; shift 2 ;;
    --build-only) BUILD_ONLY=1; shift ;;
    *) echo "fuzz.sh: unknown argument '$1' (--time S --targets \"...\" --jobs N --build-only)" >&2; exit 2 ;;
  esac
done
command -v clang++ > /dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 1; }

B=build-fuzz
T0=$(date +%s)
FLAGS="-O1 -gline-tables-only -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all"
mkdir -p "$B"
CC=clang CXX=clang++ cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="$FLAGS" \
  -DCMAKE_C_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCEC_FUZZ=ON \
  -DBUILD_TESTING=OFF > "$B/fuzz.cmake.log" 2>&1 || { echo "fuzz.sh: cmake failed (see $B/fuzz.cmake.log)"; exit 1; }
bins=()
for t in $TARGETS; do bins+=("fuzz_$t"); done
ninja -C "$B" -j "$JOBS" "${bins[@]}" > "$B/fuzz.build.log" 2>&1 ||
  { echo "fuzz.sh: build failed (see $B/fuzz.build.log)"; tail -20 "$B/fuzz.build.log"; exit 1; }
echo "fuzz.sh: built ${bins[*]} in $(($(date +%s) - T0)) s ($B/)"
((BUILD_ONLY)) && exit 0

# Seeds: valid inputs written by the product (the normal build's cec), once.
S=$B/seeds
CEC=build/cec
if [ ! -x "$CEC" ]; then echo "fuzz.sh: $CEC not built (scripts/build.sh or ninja -C build cec)" >&2; exit 1; fi
seed_dir() { mkdir -p "$S/$1"; echo "$S/$1"; }
if [ ! -f "$S/.done" ]; then
  echo "fuzz.sh: writing seed corpora into $S/"
  W=$B/seed_work && rm -rf "$W" && mkdir -p "$W"
  export CEC_THREADS=1
  # An episode store of a few PPO episodes on a small maze: one episode file per seed.
  "$CEC" collect ppo scripts/configs/ppo_goal_maze_cpu.yaml total_frames=4096 num_envs=4 rollout=64 env.difficulty=2 levels=[] \
    --out "$W/ppo" > "$W/ppo.log" 2>&1 || { echo "fuzz.sh: seed store failed (see $W/ppo.log)"; exit 1; }
  n=0
  for f in "$W"/ppo/episodes/*.h5; do cp "$f" "$(seed_dir episode_store)/store_$n.h5"; n=$((n + 1)); done
  # RoboMimic demos (low-dim, and with cameras): tiny files of 6 demos.
  for task in lift can; do
    "$CEC" collect demos "$task" --n 6 --out "$(seed_dir robomimic)/$task.hdf5" --max-steps 400 > "$W/demos.log" 2>&1 ||
      { echo "fuzz.sh: seed demos failed (see $W/demos.log)"; exit 1; }
  done
  "$CEC" collect demos lift --n 6 --images --out "$(seed_dir robomimic)/lift_image.hdf5" > "$W/demos.log" 2>&1 ||
    { echo "fuzz.sh: seed demos failed (see $W/demos.log)"; exit 1; }
  # A checkpoint of the synthetic config (what fuzz_checkpoint loads into) and its export.
  "$CEC" train scripts/configs/train_synthetic.yaml train.total_steps=2 train.warmup_steps=1 train.checkpoint_every=2 \
    name=synthetic runs_dir="$W/runs" > "$W/train.log" 2>&1 || { echo "fuzz.sh: seed training failed (see $W/train.log)"; exit 1; }
  cp "$W"/runs/synthetic/checkpoints/step_*.pt "$(seed_dir checkpoint)/"
  "$CEC" export "$W/runs/synthetic" --out "$(seed_dir policy)/synthetic.pt" > "$W/export.log" 2>&1 ||
    { echo "fuzz.sh: seed export failed (see $W/export.log)"; exit 1; }
  # Configs: every shipped config, prefixed by the byte that selects its command (fuzz_config.cpp).
  i=0
  for f in scripts/configs/*.yaml; do
    case "$(basename "$f")" in train_*) k='\x00' ;; ppo_*) k='\x01' ;; eval_*) k='\x02' ;; *) continue ;; esac
    { printf "$k"; cat "$f"; } > "$(seed_dir config)/$(basename "$f")"
    i=$((i + 1))
  done
  printf '\x00train.lr=1e-3\ntrain.total_steps=10\npolicy.txl.layers=1\n' > "$(seed_dir overrides)/train"
  printf '\x01total_frames=1000\nenv.difficulty=3\nlevels=[2, 3]\n' > "$(seed_dir overrides)/ppo"
  printf '\x05eval.runs=2\neval.sequencing.test_episodes=3\nlabel=x\n' > "$(seed_dir overrides)/eval"
  printf '\x02method=bc_rnn\nbc_rnn.rnn_hidden=16\n' > "$(seed_dir overrides)/bc_rnn"
  # Evaluation summaries: the ones under runs/ when present, and one hand-written.
  find runs -name summary.json 2>/dev/null | head -20 | while read -r f; do cp "$f" "$(seed_dir json)/$(echo "$f" | tr / _)"; done
  printf '{"method": "m", "task": "goal_maze", "runs": 2, "success_mean": 0.5, "success_std": 0.1, "x": [1, 2.5e3, "a\\u00e9", true, null]}' > "$(seed_dir json)/hand.json"
  touch "$S/.done"
fi

# allocator_may_return_null: an absurd request (above ASan's 1 TiB maximum) returns NULL, as glibc's
# malloc does in production, so the caller's error path runs (libhdf5 asks for sizes read from a
# corrupt file's metadata and fails cleanly on NULL); requests between 1 GiB and that are findings
# (-malloc_limit_mb). LeakSanitizer: libhdf5's own error-path leaks suppressed (lsan.supp).
export ASAN_OPTIONS="allocator_may_return_null=1:detect_leaks=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$REPO/scripts/sanitizer/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export CEC_THREADS=1
status=0
mkdir -p "$B/findings" "$B/corpus"
for t in $TARGETS; do
  mkdir -p "$B/corpus/$t" "$S/$t"
  log=$B/fuzz_$t.log
  touch "$log.start"  # findings of this run only: older ones stay in findings/ until fixed and moved
  # -timeout: one input over 10 s is a hang; -malloc_limit_mb: one allocation over 1 GiB (a size
  # read from the file and not capped) is a finding; the RSS limit bounds the whole process.
  "$B/fuzz/fuzz_$t" "$B/corpus/$t" "$S/$t" -max_total_time="$TIME" -timeout=10 -rss_limit_mb=2560 \
    -malloc_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$B/findings/$t-" > "$log" 2>&1
  code=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  corpus=$(ls "$B/corpus/$t" | wc -l)
  found=$(find "$B/findings" -name "$t-*" -newer "$log.start" | wc -l)
  echo "  fuzz_$t: exit $code, ${execs:-0} executions in $TIME s, corpus $corpus, findings $found"
  if [ "$code" -ne 0 ] || [ "$found" -ne 0 ]; then
    status=1
    grep -m3 -E "fuzz finding|ERROR: (AddressSanitizer|libFuzzer)|runtime error|SUMMARY" "$log" | sed 's/^/    /'
  fi
done
echo "fuzz.sh: $( ((status)) && echo FINDINGS || echo "no findings" ) in $(($(date +%s) - T0)) s"
exit $status
