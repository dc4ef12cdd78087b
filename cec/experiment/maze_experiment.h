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
#include <optional>
#include <string>
#include <vector>

#include "cec/core/enum_names.h"
#include "cec/data/sequence_loader.h"
#include "cec/eval/eval_modes.h"
#include "cec/eval/evaluator.h"
#include "cec/rl/explorer_source.h"
#include "cec/rl/ppo_learner.h"
#include "cec/train/trainer_options.h"
#include "curricula/curriculum_spec.h"
#include "envs/maze/maze_env.h"
#include "models/cec_policy.h"

namespace cec::experiment {

// How the runner builds its curricula's training sequences.
// kRelease (the default): the public release's layouts. Learning progress: ONE level of
//   lp_episodes episodes evenly spaced over the source agent's whole recording (first and last
//   included, in learning order); a sequence is lp_sequence_episodes CONSECUTIVE picks from a
//   uniformly drawn start (a local window of the learning history). Task difficulty: per train
//   level td_episodes_per_level episodes evenly spaced over that level's whole recording; one C
//   in [1, td_c_max] per sequence for every level, C consecutive picks per level.
// kStageBins (the earlier layout, for comparison): learning progress split by stage into
//   lp_sequence_episodes levels with one random episode per level (every sequence runs from the
//   worst stage to the best); task difficulty: the last td_episodes_per_level episodes of each
//   level, a fresh C per level and C random distinct episodes.
enum class SequenceLayout { kRelease, kStageBins };

// Where the learning-progress rows' data comes from.
// kPpo (the default): the PPO source agent at the test level (its recorded learning).
// kExplorer: the positive control of cross-episodic memory (docs/science.md): envs::maze::Explorer
//   plays `explorer.worlds` worlds for `explorer.episodes_per_world` episodes each (one maze, goal
//   and spawn pose per world), remembering the goal across a world's episodes once it has seen it
//   (rl::record_explorer). A training sequence is one world's first lp_sequence_episodes episodes
//   (windows aligned to the worlds, validation by whole worlds); the evaluation keeps one world
//   per test run when env.world_episodes is 0. Only the learning-progress rows (lp, lp_wiped,
//   lp_no_cross, lp_no_cross_kept) run; no PPO is trained.
enum class LpSource { kPpo, kExplorer };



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
  eval::SequencingMode sequencing = eval::SequencingMode::kFixed;

  template <class V>
  void fields(V& v) {
    v("row", row);
    v("levels", levels);
    v("episodes_per_level", episodes_per_level);
    v("context_len", context_len);
    v("sequencing", sequencing);
  }
};

// The rows the runner can evaluate, as the paper's tables name them (cec report's row labels),
// and two diagnostics that are no method of the paper: a trained CEC agent evaluated with its
// memory wiped at every episode start (does its memory of earlier episodes help it?). Each
// ablation without cross-episodic attention is evaluated under two protocols: memory wiped at
// every test episode (trained as tested; the paper's row label) and memory kept across the run
// (deployed exactly like CEC; "..., memory kept"). `all` is the paper's methods and both
// protocols, not the diagnostics. The generalisation probes evaluate the paper's probe rows: one
// task-difficulty agent (fixed sequencing), no ablations or diagnostics.
//
// A row is data: the run it evaluates (one of the replicate's training jobs, named as its run
// folder, or a PPO source agent's folder), how the policy's memory is kept and how the test run is
// sequenced. The training jobs a plan holds are the ones its rows read.
struct MethodInfo {
  std::string key;
  std::string label;
  bool in_all;              // part of `methods: [all]`
  bool in_probes;           // evaluated by the generalisation probes too
  std::string probe_label;  // its label in a probe's table (empty: label)
  std::string run;          // the run folder it evaluates: cec_td, cec_lp, ..., dt_md, ppo_lp, ppo_td
  eval::PolicyKind kind;    // kTrained: a run of `cec train` (CEC, BC, DT, AT); kPpo: a source agent
  std::optional<bool> reset_each_episode;  // unset: the policy's own rule (PPO, DT, AT)
  eval::SequencingMode sequencing;  // fixed / auto: the test run walks the train levels first
};
const std::vector<MethodInfo>& method_infos();

// A row a config adds to the table (`rows:`), chosen in `methods:` by its key: one of the runs the
// table's rows read, evaluated another way. Its policy kind is the run's (ppo_lp, ppo_td: the PPO
// source agents; any other: a training run of `cec train`), and a sequenced test run walks the
// train levels.
struct ExtraRow {
  std::string key;
  std::string label;  // its row label (cec report's)
  std::string run;    // cec_td, cec_lp, cec_td_no_cross_episodic, cec_lp_no_cross_episodic, bc_expert,
                      // dt_md, dt_sd, at_md, at_sd, ppo_lp, ppo_td or a config job's run
  std::optional<bool> reset_each_episode;  // unset: the policy's own rule
  eval::SequencingMode sequencing = eval::SequencingMode::kNone;
  bool in_probes = false;  // evaluated by the generalisation probes too

  template <class V>
  void fields(V& v) {
    v("key", key);
    v("label", label);
    v("run", run);
    v("reset_each_episode", reset_each_episode);
    v("sequencing", sequencing);
    v("in_probes", in_probes);
  }
};

// The training jobs a replicate can hold, as data: a job is planned when a chosen row of the table
// (method_infos(), or a config's `rows:`) evaluates its run. Its method is CEC's or a registered
// return-conditioned baseline's (dt, at: the experiment's dt_config / at_config), its data the
// experiment's task-difficulty or learning-progress curriculum, the single-difficulty one (DT / AT
// only) or the expert's episodes (CEC only: BC w/ expert data), and a CEC job trains with or
// without cross-episodic attention.
// A config adds jobs of its own (`jobs:`, read by rows of its own): a CEC, DT or AT run on one of
// the experiment's curricula, trained as the table's jobs are.
enum class JobData { kTaskDifficulty, kLearningProgress, kSingleDifficulty, kExpert };
struct JobInfo {
  std::string run;     // its run folder (the rows' `run`)
  std::string method;  // models::kCecMethod, rc::kDtMethod or rc::kAtMethod
  JobData data = JobData::kTaskDifficulty;
  bool cross_episodic = true;  // CEC's attention across episodes (a CEC job)

  template <class V>
  void fields(V& v) {
    v("run", run);
    v("method", method);
    v("data", data);
    v("cross_episodic", cross_episodic);
  }
};
// In training order; the td_variants' CEC runs are planned after the CEC jobs, a config's own jobs
// after the table's of their kind.
const std::vector<JobInfo>& job_infos();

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
  SequenceLayout layout = SequenceLayout::kRelease;  // see SequenceLayout
  LpSource lp_source = LpSource::kPpo;               // see LpSource
  // lp_source explorer: the demonstrator's recording; its env is the experiment's at the test
  // level, its seed the replicate's ppo.seed.
  rl::ExplorerData explorer;
  int64_t lp_episodes = 300;               // LP curriculum: episodes evenly spaced over the recording
  int64_t lp_sequence_episodes = 9;        // episodes per LP sequence (paper: 9, Irreversible Path 8)
  int64_t td_episodes_per_level = 100;     // TD curriculum: episodes per train level (paper: 100)
  int64_t td_c_max = 5;                    // C in [1, td_c_max] (paper: 5, Irreversible Path 3)
  // Training seeds: one replicate of the whole experiment per seed (source agents, data order,
  // training and evaluation), in <out>/seed_<s>/. Replicate s adds 1000 * s to every configured
  // seed (ppo.seed, train.seed, loader.seed, eval.seed; the baselines' train.seed), so seed 0 is
  // the config as written. Tables give the mean over seeds with a 95% t-interval and paired
  // differences (cec/eval/seed_stats.h).
  std::vector<int64_t> seeds{0, 1, 2};
  // BC w/ expert data: the last episodes at the test level of the better RL oracle (the paper's
  // "best performing RL oracle"), as many as the task-difficulty curriculum holds.
  int64_t bc_episodes = 600;
  int imitation_parallel = 2;              // imitation runs trained side by side, one thread each
  models::CecPolicyOptions policy;
  data::LoaderOptions loader;
  train::TrainerOptions train;
  eval::EvaluatorOptions eval;
  // What is trained and evaluated (method_infos() keys, in table order). The default is the main
  // job's nine rows (both ablations under both protocols); "all" stands for every method.
  // Rows added to the table (ExtraRow): more evaluations of the runs the table's rows read, or of
  // the config's own jobs.
  std::vector<ExtraRow> rows;
  // Training jobs added to the table (JobInfo), planned when a row reads them.
  std::vector<JobInfo> jobs;
  std::vector<std::string> methods{"td_fixed",    "lp",         "td_no_cross",         "td_no_cross_kept",
                                   "lp_no_cross", "lp_no_cross_kept", "bc_expert", "rl_oracle",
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
    v("layout", layout);
    v("lp_source", lp_source);
    v("explorer", explorer);
    v("seeds", seeds);
    v("lp_episodes", lp_episodes);
    v("lp_sequence_episodes", lp_sequence_episodes);
    v("td_episodes_per_level", td_episodes_per_level);
    v("td_c_max", td_c_max);
    v("bc_episodes", bc_episodes);
    v("imitation_parallel", imitation_parallel);
    v("policy", policy);
    v("loader", loader);
    v("train", train);
    v("eval", eval);
    v("methods", methods);
    v("rows", rows);
    v("jobs", jobs);
    v("setting", setting);
    v("main_evaluation", main_evaluation);
    v("generalisation", generalisation);
    v("td_variants", td_variants);
    v("dt_config", dt_config);
    v("at_config", at_config);
    v("baseline_steps", baseline_steps);
  }
};

// The seed of a component (PPO, loader, training, evaluation) in the replicate of training seed
// `seed`: the configured value plus 1000 * seed. The one seed rule of the runner.
int64_t replicate_seed(int64_t configured, int64_t seed);


// One training run of the plan: its run-folder name, the data it trains on (the curriculum and
// loader options as planned; BC w/ expert data picks its source store when it runs) and the call
// that trains it (or reuses it).
struct TrainingJob {
  std::string name;
  data::DataOptions data;
  std::function<std::string()> run;  // returns the run folder
};

// One replicate: the experiment at one training seed, in its own folder.
struct Replicate {
  int64_t seed = 0;
  MazeExperimentConfig config;  // out = <out>/seed_<seed>, the component seeds replicate_seed()
  rl::PpoOptions lp, td;          // the source agents: PPO at the test level, curriculum PPO
  std::vector<TrainingJob> jobs;  // CEC, BC, DT/AT and the variants' runs, in training order
  std::vector<std::string> variant_runs;  // the run of each td_variant
};

// Everything the stages run, resolved and checked.
struct ExperimentPlan {
  MazeExperimentConfig config;  // with the env's observation shapes and action count applied
  std::string where;            // the config's name in errors and logs
  std::vector<std::string> methods;  // expanded ("all"), unique, in the config's order
  int64_t n_actions = 0, horizon = 0;
  std::vector<Replicate> replicates;  // one per seed, in the config's order
};

// Checks the config (unknown methods and variant levels are input errors naming `where` and the
// key, with the allowed values) and builds the plan. Touches nothing on disk.
ExperimentPlan plan_maze_experiment(MazeExperimentConfig config, const std::string& where);
// "FILE: valid. Source agents: ... Training runs: ... Evaluations: ..." (`cec quickstart --check`).
std::string describe_plan(const ExperimentPlan& plan);
// Runs the stages into config.out (every replicate's stage 1, then every stage 2, ...), prints the
// table over seeds and writes report.md (and each replicate's own report.md) and success.png.
void run_maze_experiment(const ExperimentPlan& plan);

}  // namespace cec::experiment

namespace cec::core {
template <>
struct EnumNames<experiment::SequenceLayout> {
  static std::vector<std::pair<experiment::SequenceLayout, const char*>> values() {
    return {{experiment::SequenceLayout::kRelease, "release"}, {experiment::SequenceLayout::kStageBins, "stage_bins"}};
  }
};
template <>
struct EnumNames<experiment::LpSource> {
  static std::vector<std::pair<experiment::LpSource, const char*>> values() {
    return {{experiment::LpSource::kPpo, "ppo"}, {experiment::LpSource::kExplorer, "explorer"}};
  }
};
template <>
struct EnumNames<experiment::JobData> {
  static std::vector<std::pair<experiment::JobData, const char*>> values() {
    return {{experiment::JobData::kTaskDifficulty, "task_difficulty"},
            {experiment::JobData::kLearningProgress, "learning_progress"},
            {experiment::JobData::kSingleDifficulty, "single_difficulty"},
            {experiment::JobData::kExpert, "expert"}};
  }
};
}  // namespace cec::core
