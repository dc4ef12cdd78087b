// The maze experiment runner: the README's main job (`cec quickstart` with the embedded defaults)
// and the experiment the reproduction scripts run per task (`cec quickstart FILE`,
// scripts/reproduce/, docs/reproducing.md). An experiment is data: a MazeExperimentConfig (YAML)
// chooses the task, the methods (the paper's ten and the two ablations), generalisation probes and
// extra task-difficulty models; plan_maze_experiment checks it and builds every stage's config
// before anything runs; run_maze_experiment runs the stages (PPO source agents, CEC and the
// baselines on their data, evaluations with memory across episodes, the report). Every stage
// resumes: data, checkpoints and evaluations already in the output folder are reused.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "cec/data/sequence_loader.h"
#include "cec/eval/evaluator.h"
#include "cec/rl/ppo_learner.h"
#include "cec/train/trainer_options.h"
#include "curricula/curriculum_spec.h"
#include "envs/maze/maze_env.h"
#include "models/cec_policy.h"

namespace cec::experiment {

// A generalisation probe (paper Fig. 4): the trained agents evaluated on a changed env, one table
// column named `setting`. Unset fields keep the experiment's env and test level.
struct Probe {
  std::string setting;           // the column, e.g. "Goal Maze (obstructed)" (cec report's labels)
  std::string task;              // e.g. obstructed_goal_maze; empty: the experiment's task
  double test_difficulty = -1;   // < 0: the experiment's test level
  int action_repeat = 0;         // 0: the experiment's

  template <class V>
  void fields(V& v) {
    v("setting", setting);
    v("task", task);
    v("test_difficulty", test_difficulty);
    v("action_repeat", action_repeat);
  }
};

// One more task-difficulty CEC model (paper Fig. 5 granularity, Fig. 6 context length), trained on
// the same data as "Ours (TD)" except for what it sets, evaluated like it (fixed sequencing over
// its own levels) as the table row `row`. A variant that changes nothing is "Ours (TD)" itself.
struct TdVariant {
  std::string row;                  // e.g. "Medium", "Context 100"
  std::vector<double> levels;       // a subset of train_levels; empty: all of them
  int64_t episodes_per_level = 0;   // 0: td_episodes_per_level (keep the total: scale it up)
  int64_t context_len = 0;          // 0: the policy's; memory_size follows at twice the context
  std::string sequencing = "fixed";

  template <class V>
  void fields(V& v) {
    v("row", row);
    v("levels", levels);
    v("episodes_per_level", episodes_per_level);
    v("context_len", context_len);
    v("sequencing", sequencing);
  }
};

// The methods the runner knows, as the paper's tables name them (cec report's row labels), and two
// diagnostics that are no method of the paper: a trained CEC agent evaluated with its memory wiped
// at every episode start (does its memory of earlier episodes help it?). `all` is the paper's
// methods, not the diagnostics. The generalisation probes evaluate the paper's probe rows: one
// task-difficulty agent (fixed sequencing), no ablations or diagnostics.
struct MethodInfo {
  const char* key;
  const char* label;
  bool in_all = true;
  bool in_probes = true;
};
const std::vector<MethodInfo>& method_infos();

// Every number of the experiment, with the CPU-scale defaults that finish in about 20 minutes on
// 2 cores (docs/quickstart.md explains each choice and how it scales down the paper's protocol).
struct MazeExperimentConfig {
  std::string out = "runs/quickstart";
  std::string title = "Quickstart: CEC";  // the report's heading
  envs::maze::MazeEnvOptions env;
  // The paper's ladder 5/10/15 -> 20 rooms scaled down to 2/3 -> 4 (distinct maze sizes 9, 11,
  // 13), on which PPO with normalised symbolic planes improves within the budget (docs/ppo.md).
  double test_difficulty = 4;              // rooms at test time (paper: 20)
  std::vector<double> train_levels{2, 3};  // task-difficulty levels (paper: 5, 10, 15)
  rl::PpoOptions ppo;
  int64_t lp_frames = 300000;              // PPO at the test level: LP data + RL oracle
  int64_t td_frames_per_level = 120000;    // curriculum PPO per level (train levels + test)
  int64_t lp_episodes = 1200;              // LP curriculum: evenly spaced episodes ...
  int64_t lp_levels = 6;                   // ... split by stage into levels, one per sequence slot
  int64_t td_episodes_per_level = 300;
  int64_t td_c_max = 3;
  // BC w/ expert data: the last episodes at the test level of the better RL oracle (the paper's
  // "best performing RL oracle"), as many as the task-difficulty curriculum holds.
  int64_t bc_episodes = 600;
  int imitation_parallel = 2;              // imitation runs trained side by side, one thread each
  models::CecPolicyOptions policy;
  data::LoaderOptions loader;
  train::TrainerOptions train;
  eval::EvaluatorOptions eval;
  // What is trained and evaluated (method_infos() keys, in table order). The default is the main
  // job's seven rows; "all" stands for every method.
  std::vector<std::string> methods{"td_fixed", "lp", "td_no_cross", "lp_no_cross", "bc_expert", "rl_oracle",
                                   "curriculum_rl_oracle"};
  // The main evaluations' table column (cec report); empty: the task's display name.
  std::string setting;
  // false: the main rows are trained (what the probes and variants need) but not evaluated again
  // (a script that adds probes to an experiment whose main table exists).
  bool main_evaluation = true;
  std::vector<Probe> generalisation;
  std::vector<TdVariant> td_variants;
  // DT and AT: `cec train` baseline configs (method dt / at) whose model and optimiser options are
  // used; data, observations and action count come from this experiment. A relative path in a
  // config file is relative to that file. baseline_steps > 0 replaces their train.steps.
  std::string dt_config;
  std::string at_config;
  int64_t baseline_steps = 0;

  MazeExperimentConfig();  // the quickstart's defaults (maze_experiment.cpp)

  template <class V>
  void fields(V& v) {
    v("out", out);
    v("title", title);
    v("env", env);
    v("test_difficulty", test_difficulty);
    v("train_levels", train_levels);
    v("ppo", ppo);
    v("lp_frames", lp_frames);
    v("td_frames_per_level", td_frames_per_level);
    v("lp_episodes", lp_episodes);
    v("lp_levels", lp_levels);
    v("td_episodes_per_level", td_episodes_per_level);
    v("td_c_max", td_c_max);
    v("bc_episodes", bc_episodes);
    v("imitation_parallel", imitation_parallel);
    v("policy", policy);
    v("loader", loader);
    v("train", train);
    v("eval", eval);
    v("methods", methods);
    v("setting", setting);
    v("main_evaluation", main_evaluation);
    v("generalisation", generalisation);
    v("td_variants", td_variants);
    v("dt_config", dt_config);
    v("at_config", at_config);
    v("baseline_steps", baseline_steps);
  }
};

// One training run of the plan: its run-folder name and the call that trains it (or reuses it).
struct TrainingJob {
  std::string name;
  std::function<std::string()> run;  // returns the run folder
};

// Everything the stages run, resolved and checked.
struct ExperimentPlan {
  MazeExperimentConfig config;  // with the env's observation shapes and action count applied
  std::string where;            // the config's name in errors and logs
  std::vector<std::string> methods;  // expanded ("all"), unique, in the config's order
  int64_t n_actions = 0, horizon = 0;
  rl::PpoOptions lp, td;          // the source agents: PPO at the test level, curriculum PPO
  std::vector<TrainingJob> jobs;  // CEC, BC, DT/AT and the variants' runs, in training order
  std::vector<std::string> variant_runs;  // the run of each td_variant
};

// Checks the config (unknown methods and variant levels are input errors naming `where` and the
// key, with the allowed values) and builds the plan. Touches nothing on disk.
ExperimentPlan plan_maze_experiment(MazeExperimentConfig config, const std::string& where);
// "FILE: valid. Source agents: ... Training runs: ... Evaluations: ..." (`cec quickstart --check`).
std::string describe_plan(const ExperimentPlan& plan);
// Runs the stages into config.out, prints the table and writes report.md and success.png.
void run_maze_experiment(const ExperimentPlan& plan);

}  // namespace cec::experiment
