# Shared by scripts/reproduce/*.sh (sourced, not run): the command line, the cec binary and the
# stages every script is made of. Each stage resumes: data that exists is reused, training
# continues from its newest checkpoint (`--resume`), so a killed script is re-run with the same
# command. Results land in OUT (default runs/reproduce/<scale>/), shared by the scripts of one
# scale: the generalisation, ablation, granularity and context scripts reuse what main_results.sh
# and robomimic_mh.sh trained.
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
SCALE=cpu
OUT=""
CEC=${CEC:-}

usage() {
  cat <<USAGE
usage: $0 [--scale smoke|cpu|paper] [--out DIR] [--cec BINARY]
  --scale  smoke: every stage at toy size (about a minute; the test suite runs it)
           cpu:   sized for this 2-core machine (hours); what docs/reproducing.md reports
           paper: the paper's settings (days on a GPU machine)
  --out    results folder (default runs/reproduce/<scale>, shared by the scripts of one scale)
  --cec    the cec binary (default \$CEC, else build/cec of this checkout, built by scripts/setup.sh)
${DESCRIPTION:-}
USAGE
}

parse_args() {
  while [ $# -gt 0 ]; do
    case "$1" in
      --scale) SCALE=${2:?--scale needs a value}; shift 2 ;;
      --out) OUT=${2:?--out needs a folder}; shift 2 ;;
      --cec) CEC=${2:?--cec needs a binary}; shift 2 ;;
      -h|--help) usage; exit 0 ;;
      *) echo "$0: unknown argument '$1' (expected --scale, --out, --cec)" >&2; usage >&2; exit 2 ;;
    esac
  done
  case "$SCALE" in
    smoke|cpu|paper) ;;
    *) echo "$0: --scale: expected smoke, cpu or paper, found '$SCALE'" >&2; exit 2 ;;
  esac
  OUT=${OUT:-runs/reproduce/$SCALE}
  if [ -z "$CEC" ]; then
    CEC=$REPO/build/cec
    [ -x "$CEC" ] || "$REPO/scripts/setup.sh"
  fi
  [ -x "$CEC" ] || { echo "$0: no cec binary at $CEC" >&2; exit 2; }
  mkdir -p "$OUT"
  START=$(date +%s)
}

# The config of a scale: the cpu files serve the smoke runs, with SMOKE_* overrides on top.
config_scale() { [ "$SCALE" = paper ] && echo paper || echo cpu; }

# Toy sizes for the maze experiment runner (`cec quickstart`): a few PPO updates, a few training
# steps, two runs of two test episodes, every method. Exercises every stage, measures nothing.
SMOKE_MAZE=(methods=[all] lp_frames=2048 td_frames_per_level=1024 ppo.num_envs=4 ppo.rollout=64 ppo.bptt=16 ppo.minibatches=2
  ppo.checkpoint_every=1000 env.horizon=16 seeds=[0] lp_episodes=24 lp_sequence_episodes=3 td_episodes_per_level=6 bc_episodes=6
  train.steps=3 train.total_steps=3 train.warmup_steps=1 train.checkpoint_every=3 train.log_every=1
  loader.chunk_len=32 loader.max_chunks=2 loader.batch_size=2 policy.txl.context_len=32 policy.txl.memory_size=64
  baseline_steps=2 eval.runs=2 eval.batch=2 eval.sequencing.test_episodes=2 eval.sequencing.fixed_episodes=1
  eval.sequencing.auto_cap=2)

# maze_experiment TASK [key=value ...]: the maze runner on scripts/reproduce/maze/TASK_<scale>.yaml
# into OUT/maze/TASK.
maze_experiment() {
  local task=$1
  shift
  local extra=()
  [ "$SCALE" = smoke ] && extra=("${SMOKE_MAZE[@]}")
  echo "== $(basename "$0"): $task ($SCALE scale) -> $OUT/maze/$task"
  "$CEC" quickstart "$REPO/scripts/reproduce/maze/${task}_$(config_scale).yaml" out="$OUT/maze/$task" \
    "${extra[@]}" "$@"
}

# Toy sizes for the RoboMimic stages.
SMOKE_DEMOS=(--n 6 --max-steps 400)
SMOKE_TRAIN=(train.steps=2 train.checkpoint_every=1 train.log_every=1)
SMOKE_TRAIN_CEC=(train.total_steps=2)  # CEC's cosine horizon (baselines have theirs in their section)
SMOKE_EVAL=(eval.runs=1 eval.batch=1 eval.sequencing.test_episodes=1 manip.horizon=20)

# demos TASK [--images]: the task's Multi-Human-style demonstrations in robomimic's layout (what
# the presets name): OUT/robomimic/data/TASK/mh/low_dim.hdf5, or image.hdf5 with the cameras.
demos() {
  local task=$1 kind=low_dim
  shift
  [ "${1:-}" = --images ] && kind=image
  local file="$OUT/robomimic/data/$task/mh/$kind.hdf5"
  if [ -f "$file" ]; then echo "== reusing $file"; return; fi
  local extra=()
  [ "$SCALE" = smoke ] && extra=("${SMOKE_DEMOS[@]}")
  echo "== $(basename "$0"): demonstrations for $task -> $file"
  mkdir -p "$(dirname "$file")"
  "$CEC" collect demos "$task" --out "$file" "${extra[@]}" "$@"
}

# manip_task TASK: the task's demos for this scale (low-dim, or with the cameras at the paper scale)
# and the settings the train / eval stages then use: IMG (config suffix), SRC (the curriculum's
# source file) and EVAL_EXTRA (eval overrides).
manip_task() {
  local task=$1
  IMG="" EVAL_EXTRA=() SRC="data.curriculum.sources=[$task/mh/low_dim.hdf5]"
  if [ "$SCALE" = paper ]; then
    IMG=_image EVAL_EXTRA=(manip.cameras=true) SRC="data.curriculum.sources=[$task/mh/image.hdf5]"
    demos "$task" --images
  else
    demos "$task"
  fi
}

# train_run NAME CONFIG [key=value ...]: `cec train CONFIG` into OUT/robomimic/NAME on OUT's demos.
train_run() {
  local name=$1 config=$2
  shift 2
  local extra=()
  if [ "$SCALE" = smoke ]; then
    extra=("${SMOKE_TRAIN[@]}")
    case "$config" in train_bc_rnn_*|train_bcq_*|train_cql_*) ;; *) extra+=("${SMOKE_TRAIN_CEC[@]}") ;; esac
  fi
  echo "== $(basename "$0"): training $name ($config)"
  "$CEC" train "$REPO/scripts/configs/$config" name="$name" runs_dir="$OUT/robomimic" \
    data.curriculum.data_dir="$OUT/robomimic/data" "${extra[@]}" "$@" --resume
}

# eval_run NAME RUN CONFIG LABEL [key=value ...]: every checkpoint of OUT/robomimic/RUN evaluated
# with robomimic's rule (the best checkpoint by plain success) into OUT/robomimic/NAME.
eval_run() {
  local name=$1 run=$2 config=$3 label=$4
  shift 4
  local extra=()
  [ "$SCALE" = smoke ] && extra=("${SMOKE_EVAL[@]}")
  echo "== $(basename "$0"): evaluating $label ($run)"
  "$CEC" eval "$REPO/scripts/configs/$config" --checkpoint "$OUT/robomimic/$run" --all-checkpoints \
    name="$name" runs_dir="$OUT/robomimic" label="$label" "${extra[@]}" "$@"
}

# report TABLE DIRS... [-- cec report flags]: the paper's table from the evaluation summaries,
# into OUT/report_TABLE/ and on stdout.
report() {
  local table=$1
  shift
  local dirs=() flags=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do dirs+=("$1"); shift; done
  [ "${1:-}" = -- ] && shift
  flags=("$@")
  echo "== $(basename "$0"): table $table"
  "$CEC" report "${dirs[@]}" --paper "$table" --out "$OUT/report_$table" "${flags[@]}"
  echo "== $(basename "$0"): done in $(( ($(date +%s) - START) / 60 )) min; results in $OUT"
}

MAZE_TASKS=(goal_maze watermaze irreversible_path)
MAIN_KEYS=(td_auto td_fixed lp dt_md dt_sd at_md at_sd bc_expert rl_oracle curriculum_rl_oracle)

# The evaluation folders of the given method keys for every maze task and training seed (what
# `cec report` reads: it averages a row's seeds); a method a task's config does not run is named on
# stderr and left out (an empty table cell).
maze_evals() {
  local task key dir found
  for task in "${MAZE_TASKS[@]}"; do
    for key in "$@"; do
      found=0
      for dir in "$OUT/maze/$task"/seed_*/"eval_$key"; do
        [ -d "$dir" ] && { echo "$dir"; found=1; }
      done
      [ "$found" = 1 ] || echo "== $(basename "$0"): $task has no eval_$key (not in its config's methods)" >&2
    done
  done
}

# The action repeat of the generalisation probes: twice the training one (paper: 1 -> 2; the CPU
# scale trains at 3, so its probes act at 6).
probe_action_repeat() { [ "$SCALE" = paper ] && echo 2 || echo 6; }
