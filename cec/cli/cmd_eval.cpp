// `cec eval CONFIG --checkpoint PATH [key.sub=value ...]`: evaluates a trained run or an RL oracle
// with the paper's protocol and writes episodes.csv and summary.json into runs/<name>/.
#include <cstdio>

#include "cec/cli/command.h"
#include "cec/cli/policy_loading.h"
#include "cec/config/yaml_bind.h"
#include "cec/core/fs.h"
#include "cec/eval/eval_run.h"

namespace {

const char* kHelp =
    "cec eval CONFIG --checkpoint PATH [key.sub=value ...]\n"
    "\n"
    "Evaluates a policy with memory carried across the test episodes of each run (docs/evaluation.md).\n"
    "  CONFIG          YAML with name, runs_dir, policy (cec|ppo), reset_each_episode, label,\n"
    "                  env (maze options) and eval (runs, batch, threads, seed, sequencing);\n"
    "                  see scripts/configs/eval_*.yaml\n"
    "  --checkpoint    cec: a training run folder (newest checkpoint) or a checkpoint file;\n"
    "                  ppo: a policy file or a `cec collect ppo` run folder (policy_final.pt)\n"
    "Writes runs/<name>/episodes.csv (run,level,difficulty,episode,test,return,success,length),\n"
    "summary.json, and prints the result as a markdown table row.";

int run_eval(const std::vector<std::string>& argv) {
  const cec::core::Args args(argv);
  args.allow_only({"--checkpoint"});
  const std::string file = args.positional(0, "CONFIG");
  const std::string checkpoint = args.get("--checkpoint");
  if (checkpoint.empty()) cec::fail_input("command line", "--checkpoint", "a run folder or checkpoint", "nothing");
  const auto config = cec::config::load_options<cec::eval::EvalConfig>(file, args.overrides());
  std::string resolved;
  auto policy =
      cec::cli::load_eval_policy(config.policy, checkpoint, config.reset_each_episode, config.label, &resolved,
                                 config.greedy, config.eval.seed);
  const std::string out_dir = config.runs_dir + "/" + config.name;
  cec::core::ensure_dir(out_dir);
  cec::core::atomic_write_text(out_dir + "/config.yaml", cec::config::dump(cec::config::to_yaml(config)));
  const auto row = cec::eval::run_evaluation(config, *policy, resolved, out_dir);
  std::printf("%s", cec::eval::markdown_table({row}).c_str());
  return 0;
}

}  // namespace

CEC_COMMAND("eval", "evaluate a trained policy or RL oracle (memory across episodes)", kHelp, run_eval);
