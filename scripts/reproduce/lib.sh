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
SEEDS_ARG=""
TASKS_ARG=""

usage() {
  cat <<USAGE
usage: $0 [--scale smoke|cpu|paper] [--out DIR] [--cec BINARY] [--seeds LIST] [--tasks LIST]
  --scale  smoke: every stage at toy size (about a minute; the test suite runs it)
           cpu:   sized for this 2-core machine (hours); what docs/reproducing.md reports
           paper: the paper's settings (days on a GPU machine)
  --out    results folder (default runs/reproduce/<scale>, shared by the scripts of one scale)
  --cec    the cec binary (default \$CEC, else build/cec of this checkout, built by scripts/setup.sh)
  --seeds  training seeds, comma-separated (default 0,1,2; smoke 0): the Lift/Can replicates, and
           the maze runner's seeds=[...] (else its config's)
  --tasks  the tasks to run, comma-separated (default all the script has: goal_maze, watermaze,
           irreversible_path, lift, can); e.g. --tasks lift,can for the manipulation cells only
${DESCRIPTION:-}
USAGE
}

parse_args() {
  while [ $# -gt 0 ]; do
    case "$1" in
      --scale) SCALE=${2:?--scale needs a value}; shift 2 ;;
      --out) OUT=${2:?--out needs a folder}; shift 2 ;;
      --cec) CEC=${2:?--cec needs a binary}; shift 2 ;;
      --seeds) SEEDS_ARG=${2:?--seeds needs a list such as 0,1,2}; shift 2 ;;
      --tasks) TASKS_ARG=${2:?--tasks needs a list such as lift,can}; shift 2 ;;
      -h|--help) usage; exit 0 ;;
      *) echo "$0: unknown argument '$1' (expected --scale, --out, --cec, --seeds, --tasks)" >&2; usage >&2; exit 2 ;;
    esac
  done
  case "$SCALE" in
    smoke|cpu|paper) ;;
    *) echo "$0: --scale: expected smoke, cpu or paper, found '$SCALE'" >&2; exit 2 ;;
  esac
  OUT=${OUT:-runs/reproduce/$SCALE}
  local list=$SEEDS_ARG
  [ -n "$list" ] || { [ "$SCALE" = smoke ] && list=0 || list=0,1,2; }
  [[ "$list" =~ ^[0-9]+(,[0-9]+)*$ ]] ||
    { echo "$0: --seeds: expected comma-separated integers >= 0 such as 0,1,2, found '$list'" >&2; exit 2; }
  IFS=, read -r -a SEEDS <<< "$list"
  if [ -n "$TASKS_ARG" ]; then
    local wanted task keep_maze=() keep_manip=()
    IFS=, read -r -a wanted <<< "$TASKS_ARG"
    for task in "${wanted[@]}"; do
      case " ${MAZE_TASKS[*]} ${MANIP_TASKS[*]} " in *" $task "*) ;; *)
        echo "$0: --tasks: expected names among ${MAZE_TASKS[*]} ${MANIP_TASKS[*]}, found '$task'" >&2; exit 2 ;;
      esac
    done
    for task in "${MAZE_TASKS[@]}"; do [[ ",$TASKS_ARG," == *",$task,"* ]] && keep_maze+=("$task"); done
    for task in "${MANIP_TASKS[@]}"; do [[ ",$TASKS_ARG," == *",$task,"* ]] && keep_manip+=("$task"); done
    MAZE_TASKS=("${keep_maze[@]}") MANIP_TASKS=("${keep_manip[@]}")
  fi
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

# Toy sizes for the maze experiment runner (`cec experiment`): a few PPO updates, a few training
# steps, two runs of two test episodes, every method. Exercises every stage, measures nothing.
SMOKE_MAZE=(methods=[all] lp_frames=2048 td_frames_per_level=1024 ppo.num_envs=4 ppo.rollout=64 ppo.bptt=16 ppo.minibatches=2
  ppo.checkpoint_every=1000 env.horizon=16 seeds=[0] lp_episodes=24 lp_sequence_episodes=3 td_episodes_per_level=6 bc_episodes=6
  train.steps=3 train.total_steps=3 train.warmup_steps=1 train.checkpoint_every=3 train.log_every=1
  loader.chunk_len=32 loader.max_chunks=2 loader.batch_size=2 policy.txl.context_len=32 policy.txl.memory_size=64
  baseline_steps=2 eval.runs=2 eval.batch=2 eval.sequencing.test_episodes=2 eval.sequencing.fixed_episodes=1
  eval.sequencing.auto_cap=2)

# Toy sizes for the positive control (scripts/reproduce/maze/positive_control.yaml: factors.sh,
# dagger.sh): one seed, 4 worlds of 3 episodes, 3 training steps, two runs of four test episodes.
SMOKE_POSITIVE_CONTROL=(seeds=[0] explorer.worlds=4 explorer.episodes_per_world=3 lp_sequence_episodes=3
  env.horizon=16 train.steps=3 train.total_steps=3 train.warmup_steps=1 train.checkpoint_every=3 train.log_every=1
  loader.chunk_len=32 loader.max_chunks=2 loader.batch_size=2 policy.txl.context_len=32 policy.txl.memory_size=64
  eval.runs=2 eval.batch=2 eval.sequencing.test_episodes=4)

# maze_experiment TASK [key=value ...]: the maze runner on scripts/reproduce/maze/TASK_<scale>.yaml
# into OUT/maze/TASK.
maze_experiment() {
  local task=$1
  shift
  local extra=()
  [ "$SCALE" = smoke ] && extra=("${SMOKE_MAZE[@]}")
  [ -n "$SEEDS_ARG" ] && extra+=("seeds=[$SEEDS_ARG]")
  echo "== $(basename "$0"): $task ($SCALE scale) -> $OUT/maze/$task"
  "$CEC" experiment "$REPO/scripts/reproduce/maze/${task}_$(config_scale).yaml" out="$OUT/maze/$task" \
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

# manip_seed S: the Lift/Can stages that follow train and evaluate training seed S in
# RM=OUT/robomimic/seed_<S>/ (the demonstrations are shared: a fixed dataset, as RoboMimic's).
# Replicate S trains with train.seed = 1000·S (CEC also data.loader.seed = 1000·S: the sequences'
# order) and is evaluated with eval.seed = 12345 + 1000·S (other initial states per seed), and its
# summaries carry training_seed = S, so `cec report` averages a row over seeds. Seed 0 is the
# configs as written.
manip_seed() {
  MANIP_SEED=$1
  RM="$OUT/robomimic/seed_$MANIP_SEED"
}

# manip_evals NAME...: the evaluation folders OUT/robomimic/seed_<s>/NAME of every --seeds seed
# (one not run, e.g. of a task --tasks left out, is named on stderr and left out).
manip_evals() {
  local s name
  for name in "$@"; do
    for s in "${SEEDS[@]}"; do
      if [ -d "$OUT/robomimic/seed_$s/$name" ]; then echo "$OUT/robomimic/seed_$s/$name"
      else echo "== $(basename "$0"): no $OUT/robomimic/seed_$s/$name (not run)" >&2; fi
    done
  done
}

# train_run NAME CONFIG [key=value ...]: `cec train CONFIG` into RM/NAME on OUT's demos (manip_seed).
train_run() {
  local name=$1 config=$2
  shift 2
  local cec=1 extra=(train.seed=$((1000 * MANIP_SEED)))
  case "$config" in train_bc_rnn_*|train_bcq_*|train_cql_*) cec=0 ;; esac
  [ "$cec" = 1 ] && extra+=(data.loader.seed=$((1000 * MANIP_SEED)))
  if [ "$SCALE" = smoke ]; then
    extra+=("${SMOKE_TRAIN[@]}")
    [ "$cec" = 1 ] && extra+=("${SMOKE_TRAIN_CEC[@]}")
  fi
  echo "== $(basename "$0"): training $name ($config, seed $MANIP_SEED)"
  "$CEC" train "$REPO/scripts/configs/$config" name="$name" runs_dir="$RM" \
    data.curriculum.data_dir="$OUT/robomimic/data" "${extra[@]}" "$@" --resume
}

# eval_run NAME RUN CONFIG LABEL [key=value ...]: every checkpoint of RM/RUN evaluated with
# robomimic's rule (the best checkpoint by plain success) into RM/NAME (manip_seed).
eval_run() {
  local name=$1 run=$2 config=$3 label=$4
  shift 4
  local extra=(eval.seed=$((12345 + 1000 * MANIP_SEED)) training_seed="$MANIP_SEED")
  [ "$SCALE" = smoke ] && extra+=("${SMOKE_EVAL[@]}")
  echo "== $(basename "$0"): evaluating $label ($run, seed $MANIP_SEED)"
  "$CEC" eval "$REPO/scripts/configs/$config" --checkpoint "$RM/$run" --all-checkpoints \
    name="$name" runs_dir="$RM" label="$label" "${extra[@]}" "$@"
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
MANIP_TASKS=(lift can)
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
