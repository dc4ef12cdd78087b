// `cec quickstart [CONFIG] [key=value ...] [--check]`: the README's main job with the embedded
// defaults; `cec experiment CONFIG [key=value ...] [--check]`: the maze experiment a CONFIG
// describes (the reproduction scripts' runner). Both run cec/experiment/maze_experiment.h.
#include <cstdio>

#include "cec/cli/command.h"
#include "cec/core/yaml_bind.h"
#include "cec/core/args.h"
#include "cec/experiment/maze_experiment.h"

namespace {

using namespace cec;

const char* kQuickstartHelp =
    "cec quickstart [CONFIG] [key.sub=value ...] [--check]\n"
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
    "With a CONFIG it is `cec experiment CONFIG` (its keys: `cec experiment --help`).\n"
    "Results are on the project's re-created maze, not DeepMind Lab.";

// The rows `methods:` accepts, from the runner's table (maze_experiment.h: method_infos()).
std::string rows_help() {
  std::string text = "  methods: [", diagnostics;
  size_t col = text.size();
  bool first = true;
  for (const auto& m : experiment::method_infos()) {
    const std::string& key = m.key;
    if (!m.in_all) {
      diagnostics += (diagnostics.empty() ? "" : ", ") + key;
      continue;
    }
    if (!first) text += ",";
    if (col + key.size() + 2 > 96) {
      text += "\n            ";
      col = 12;
    } else if (!first) {
      text += " ";
      col += 2;
    }
    text += key;
    col += key.size();
    first = false;
  }
  return text + "]\n            or [all] (default: the nine of the quickstart);\n"
                "            diagnostics, not in [all]: " + diagnostics + " (the trained agent with\n"
                "            its memory wiped at every episode start)\n";
}

std::string experiment_help() {
  return "cec experiment CONFIG [key.sub=value ...] [--check]\n"
         "\n"
         "Runs the maze experiment CONFIG describes, once per training seed (each replicate in\n"
         "<out>/seed_<s>/): PPO source agents, the training runs its rows read, their evaluations with\n"
         "memory across episodes and the table over seeds (the stages of `cec quickstart --help`, which\n"
         "runs the embedded default of this runner). The reproduction scripts' runner (scripts/reproduce/,\n"
         "docs/reproducing.md). CONFIG sets the task (env.task, test_difficulty, train_levels) and chooses\n" +
         rows_help() +
         "            (each row names the run it evaluates, its memory rule and sequencing;\n"
         "            DT/AT read their model from dt_config / at_config, a `cec train` baseline config)\n"
         "  rows: [{key:, label:, run:, reset_each_episode:, sequencing:, in_probes:}]  rows of your own:\n"
         "            one of the runs above (cec_td, cec_lp, ..., dt_md, ppo_lp, ppo_td) or a job of your own\n"
         "            evaluated another way, chosen in methods by its key\n"
         "  jobs: [{run:, method: cec|dt|at, data: task_difficulty|learning_progress|single_difficulty|expert,\n"
         "          cross_episodic:}]  training runs of your own, trained when a row reads them\n"
         "  seeds: [S, ...]  training seeds (replicate S adds 1000 * S to every configured seed)\n"
         "  layout: release | stage_bins; lp_episodes, lp_sequence_episodes, td_episodes_per_level,\n"
         "            td_c_max   the curricula's sizes\n"
         "  generalisation: [{setting: COLUMN, task:, test_difficulty:, action_repeat:}]  probes\n"
         "  td_variants: [{row: ROW, levels:, episodes_per_level:, context_len:, sequencing:}]\n"
         "            more task-difficulty models (curriculum granularity, context length)\n"
         "  setting: COLUMN   the main evaluations' column for `cec report` (default: the task's name).\n"
         "  --check  validates the config and prints what it would train and evaluate.\n"
         "Every evaluation folder <out>/seed_<s>/eval_*/summary.json is what `cec report` reads (it\n"
         "averages the seeds of a row). Every stage resumes. Results are on the project's re-created\n"
         "maze, not DeepMind Lab.";
}

// The embedded default (file empty) or a CONFIG, with the overrides; --check only plans.
int run_experiment_file(const core::Args& args, const std::string& file) {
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

int run_quickstart(const std::vector<std::string>& argv) {
  const core::Args args(argv, {"--check"});
  args.allow_only({"--check"});
  return run_experiment_file(args, args.positionals().empty() ? "" : args.positionals()[0]);
}

int run_experiment(const std::vector<std::string>& argv) {
  const core::Args args(argv, {"--check"});
  args.allow_only({"--check"});
  return run_experiment_file(args, args.positional(0, "CONFIG (a maze experiment config, e.g. scripts/reproduce/maze/goal_maze_cpu.yaml)"));
}

}  // namespace

CEC_COMMAND("quickstart", "the main job: a small end-to-end CEC experiment on the goal maze (CPU scale)", kQuickstartHelp,
            run_quickstart);
CEC_COMMAND("experiment", "run the maze experiment a CONFIG describes (the reproduction scripts' runner)",
            experiment_help(), run_experiment);
