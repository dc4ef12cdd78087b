// `cec train CONFIG [key.sub=value ...] [--resume]`: trains a CEC policy, or one of the paper's
// baselines (`method: dt|at|bc_rnn|bcq|cql`), into runs/<name>/.
#include <cstdio>

#include "cec/cli/command.h"
#include "cec/config/train_config_file.h"
#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/experiment/methods.h"

namespace {

const char* kTrainHelp =
    "cec train CONFIG [key.sub=value ...] [--resume]\n"
    "\n"
    "Trains a CEC policy on curricular sequences (docs/training.md), or with `method: dt|at|bc_rnn|bcq|cql`\n"
    "one of the paper's baselines on the episodes of a curriculum (docs/baselines.md).\n"
    "  CONFIG            YAML file with the sections name, runs_dir, preset, source, policy, data,\n"
    "                    synthetic, train (see scripts/configs/train_*.yaml)\n"
    "  key.sub=value     overrides any config key, e.g. train.steps=2000 name=goal_maze_td\n"
    "  --resume          continue from the newest checkpoint in runs/<name>/checkpoints\n"
    "\n"
    "`data_file: FILE` reads a curriculum preset (scripts/configs/curricula/*.yaml) into data first.\n"
    "`preset: maze|manip` starts policy, data.loader and train from the paper's values (its\n"
    "appendix) before the file's keys apply. `source: synthetic` trains on generated sequences\n"
    "(no dataset needed: smoke runs, trainer benchmarks).\n"
    "Baseline configs: name, runs_dir, method, data_file, data, train (steps, seed, log_every,\n"
    "checkpoint_every, keep_checkpoints) and the method's section (scripts/configs/train_<method>_*.yaml).\n"
    "Writes runs/<name>/config.yaml (the resolved config), metrics.csv (step, loss, lr, grad_norm,\n"
    "tokens_per_s, elapsed_s) and checkpoints/step_<N>.pt. A terminal shows a progress bar.\n"
    "CEC_THREADS sets the thread count (fix it for bitwise-reproducible runs).\n"
    "Under `cec launch --nproc N` (or with WORLD_SIZE, RANK, MASTER_ADDR, MASTER_PORT set) this is one\n"
    "replica of a data-parallel job: the batch is split over the ranks (docs/distributed.md).";

int run_train(const std::vector<std::string>& argv) {
  const cec::core::Args args(argv, {"--resume"});
  args.allow_only({"--resume"});
  const std::string file = args.positional(0, "CONFIG");
  if (args.positionals().size() > 1)
    cec::fail_input("command line", "arguments", "one CONFIG file and key.sub=value overrides",
                    "'" + args.positionals()[1] + "'");
  // The config reader decides the method (CEC or a registered one); the method trains it.
  const auto any = cec::config::load_any_train_config(file, args.overrides());
  const auto method = cec::experiment::find_trained_method(cec::experiment::train_config_method(any), file);
  const std::string line = method.train(any, args.has("--resume"), file);
  if (!line.empty()) std::printf("%s\n", line.c_str());
  return 0;
}

}  // namespace

CEC_COMMAND("train", "train a CEC policy or a baseline (DT, AT, BC-RNN, BCQ, CQL)", kTrainHelp, run_train);
