// `cec quickstart [CONFIG] [key=value ...] [--check]`: the README's main job with the embedded
// defaults, and the maze experiment runner of the reproduction scripts with a CONFIG
// (cec/experiment/maze_experiment.h runs it).
#include <cstdio>

#include "cec/cli/command.h"
#include "cec/config/yaml_bind.h"
#include "cec/core/args.h"
#include "cec/experiment/maze_experiment.h"

namespace {

using namespace cec;

const char* kQuickstartHelp =
    "cec quickstart [CONFIG] [key.sub=value ...]\n"
    "\n"
    "Runs the whole pipeline on the goal maze at CPU scale (docs/quickstart.md), with the embedded\n"
    "defaults unless CONFIG or overrides change them, once per training seed (seeds: [0, 1, 2],\n"
    "each replicate in <out>/seed_<s>/):\n"
    "  1. PPO at the test level (learning-progress data, RL oracle) and curriculum PPO over the\n"
    "     train levels up to the test level (task-difficulty data, curriculum RL oracle);\n"
    "  2. CEC on the learning-progress and task-difficulty curricula (the release's sequence\n"
    "     layouts, layout: release; the earlier one: layout: stage_bins), each also without\n"
    "     cross-episodic attention, and \"BC w/ expert data\" (two runs side by side);\n"
    "  3. evaluation with memory across episodes (20 runs of 100 test episodes per seed), the\n"
    "     ablations under both protocols (memory wiped per episode / kept across the run);\n"
    "  4. the table over seeds (means, 95% t-intervals, paired differences, success by quarter of\n"
    "     the test run) on stdout, <out>/report.md, <out>/success.png, and each seed's report.md.\n"
    "Every stage resumes: a second run reuses the collected data and trained checkpoints.\n"
    "\n"
    "It is also the maze experiment runner of scripts/reproduce/ (docs/reproducing.md): a CONFIG\n"
    "sets the task (env.task, test_difficulty, train_levels) and chooses\n"
    "  methods: [td_auto, td_fixed, lp, dt_md, dt_sd, at_md, at_sd, bc_expert, rl_oracle,\n"
    "            curriculum_rl_oracle, td_no_cross, td_no_cross_kept, lp_no_cross,\n"
    "            lp_no_cross_kept] or [all] (default: the nine of the quickstart);\n"
    "            diagnostics, not in [all]: td_fixed_wiped, lp_wiped (the trained agent with its\n"
    "            memory wiped at every episode start)\n"
    "            DT/AT read their model from dt_config / at_config (a `cec train` baseline config)\n"
    "  seeds: [S, ...]  training seeds (replicate S adds 1000 * S to every configured seed)\n"
    "  layout: release | stage_bins; lp_episodes, lp_sequence_episodes, td_episodes_per_level,\n"
    "            td_c_max   the curricula's sizes\n"
    "  generalisation: [{setting: COLUMN, task:, test_difficulty:, action_repeat:}]  probes\n"
    "  td_variants: [{row: ROW, levels:, episodes_per_level:, context_len:, sequencing:}]\n"
    "            more task-difficulty models (curriculum granularity, context length)\n"
    "  setting: COLUMN   the main evaluations' column for `cec report` (default: the task's name).\n"
    "Every evaluation folder <out>/seed_<s>/eval_*/summary.json is what `cec report` reads (it\n"
    "averages the seeds of a row).\n"
    "Results are on the project's re-created maze, not DeepMind Lab.";

int run_quickstart(const std::vector<std::string>& argv) {
  const core::Args args(argv, {"--check"});
  args.allow_only({"--check"});
  const std::string file = args.positionals().empty() ? "" : args.positionals()[0];
  const std::string where = file.empty() ? "quickstart" : file;
  experiment::MazeExperimentConfig config;
  config::from_yaml(config::load_with_overrides(file, args.overrides(), {"dt_config", "at_config"}), config, "", where);
  const auto plan = experiment::plan_maze_experiment(config, where);
  if (args.has("--check")) {
    std::printf("%s\n", experiment::describe_plan(plan).c_str());
    return 0;
  }
  experiment::run_maze_experiment(plan);
  return 0;
}

}  // namespace

CEC_COMMAND("quickstart", "the main job: a small end-to-end CEC experiment on the goal maze (CPU scale)", kQuickstartHelp,
            run_quickstart);
