// The maze experiment runner (maze_experiment.h): the config's defaults, the plan and the stages.
#include "cec/experiment/maze_experiment.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>

#include "cec/baselines/baseline_config.h"
#include "cec/baselines/rc/at.h"
#include "cec/baselines/rc/dt.h"
#include "cec/config/train_config_file.h"
#include "cec/core/yaml_bind.h"
#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/plot.h"
#include "cec/core/progress.h"
#include "cec/core/runtime.h"
#include "cec/core/thread_pool.h"
#include "cec/eval/eval_run.h"
#include "cec/eval/seed_stats.h"
#include "cec/eval/summary.h"
#include "cec/experiment/evaluation_reuse.h"
#include "cec/experiment/policy_loading.h"
#include "cec/rl/explorer_source.h"
#include "cec/train/checkpoint.h"
#include "cec/train/train_run.h"
#include "curricula/curriculum_resolver.h"

namespace cec::experiment {

const std::vector<MethodInfo>& method_infos() {
  constexpr auto Run = eval::PolicyKind::kTrained, Ppo = eval::PolicyKind::kPpo;
  constexpr auto None = eval::SequencingMode::kNone, Fixed = eval::SequencingMode::kFixed,
                 Auto = eval::SequencingMode::kAuto;
  const std::optional<bool> wiped = true, kept = false, own = std::nullopt;
  // key, label, in all, in probes, probe label, run, kind, memory, sequencing
  static const std::vector<MethodInfo> infos{
      {"td_auto", "Ours (TD, auto)", true, false, "", "cec_td", Run, kept, Auto},
      {"td_fixed", "Ours (TD, fixed)", true, true, "Ours (TD)", "cec_td", Run, kept, Fixed},
      {"lp", "Ours (LP)", true, true, "", "cec_lp", Run, kept, None},
      {"dt_md", "DT (MD)", true, true, "", "dt_md", Run, own, None},
      {"dt_sd", "DT (SD)", true, true, "", "dt_sd", Run, own, None},
      {"at_md", "AT (MD)", true, true, "", "at_md", Run, own, None},
      {"at_sd", "AT (SD)", true, true, "", "at_sd", Run, own, None},
      {"bc_expert", "BC w/ expert data", true, true, "", "bc_expert", Run, wiped, None},
      {"rl_oracle", "RL oracle", true, true, "", "ppo_lp", Ppo, own, None},
      {"curriculum_rl_oracle", "Curriculum RL oracle", true, true, "", "ppo_td", Ppo, own, None},
      {"td_no_cross", "Ours (TD) w/o cross-episodic attention", true, false, "", "cec_td_no_cross_episodic", Run,
       wiped, Fixed},
      {"td_no_cross_kept", "Ours (TD) w/o cross-episodic attention, memory kept", true, false, "",
       "cec_td_no_cross_episodic", Run, kept, Fixed},
      {"lp_no_cross", "Ours (LP) w/o cross-episodic attention", true, false, "", "cec_lp_no_cross_episodic", Run,
       wiped, None},
      {"lp_no_cross_kept", "Ours (LP) w/o cross-episodic attention, memory kept", true, false, "",
       "cec_lp_no_cross_episodic", Run, kept, None},
      {"td_fixed_wiped", "Ours (TD, fixed), memory wiped at every episode start (diagnostic)", false, false, "",
       "cec_td", Run, wiped, Fixed},
      {"lp_wiped", "Ours (LP), memory wiped at every episode start (diagnostic)", false, false, "", "cec_lp", Run,
       wiped, None},
  };
  return infos;
}

MazeExperimentConfig::MazeExperimentConfig() {
  env.task = "goal_maze";
  env.observation = envs::maze::ObservationMode::kSymbolic;
  env.horizon = 60;
  // One decision per 3 steps of 0.3 cells / 15 degrees: the oracle needs a median 28 decisions
  // on 2 rooms instead of 57 (docs/quickstart.md), so a 60-decision horizon fits the levels.
  env.action_repeat = 3;
  ppo = rl::PpoOptions::cpu_small();  // learns one room (tests/rl/test_ppo_learns.cpp)
  // Longer credit assignment and more exploration: at 0.97 / 0.01 entropy collapsed on 4+ rooms.
  ppo.gamma = 0.99;
  ppo.entropy_coef = 0.03;
  ppo.checkpoint_every = 20;
  policy = models::CecPolicyOptions::maze();
  policy.encoder(models::EncoderKind::kSymbolic);
  policy.observations({core::ObsSpec{"symbolic", {4, 9, 9}, core::DType::kUInt8}});
  policy.txl().hidden(64).layers(2).heads(4).context_len(200).memory_size(400);
  policy.symbolic().channels({16, 32}).out_dim(128);
  policy.categorical().hidden(64);
  loader.chunk_len = 200;
  loader.max_chunks = 4;
  loader.batch_size = 8;
  loader.threads = 1;
  loader.holdout = 0.1;  // every 10th episode of each level scores the validation loss
  train = train::TrainerOptions::maze();
  train.lr = 1e-3;
  // 400 steps: the held-out loss of every model has flattened by then (docs/quickstart.md);
  // 1-2.5 min per model, two side by side.
  train.warmup_steps = 40;
  train.total_steps = 400;
  train.steps = 400;
  train.checkpoint_every = 200;
  train.log_every = 20;
  eval.runs = 20;
  eval.batch = 20;
  eval.threads = 2;
  eval.sequencing.test_episodes = 100;  // the paper's run length (window 25)
}

int64_t replicate_seed(int64_t configured, int64_t seed) { return configured + 1000 * seed; }

const std::vector<JobInfo>& job_infos() {
  using baselines::rc::kAtMethod;
  using baselines::rc::kDtMethod;
  static const std::vector<JobInfo> jobs{
      {"cec_td", models::kCecMethod, JobData::kTaskDifficulty, true},
      {"cec_lp", models::kCecMethod, JobData::kLearningProgress, true},
      {"cec_td_no_cross_episodic", models::kCecMethod, JobData::kTaskDifficulty, false},
      {"cec_lp_no_cross_episodic", models::kCecMethod, JobData::kLearningProgress, false},
      {"bc_expert", models::kCecMethod, JobData::kExpert, false},
      {"dt_md", kDtMethod, JobData::kTaskDifficulty, true},
      {"dt_sd", kDtMethod, JobData::kSingleDifficulty, true},
      {"at_md", kAtMethod, JobData::kTaskDifficulty, true},
      {"at_sd", kAtMethod, JobData::kSingleDifficulty, true},
  };
  return jobs;
}

namespace {

void run_ppo(const rl::PpoOptions& options, const std::string& dir) {
  if (core::file_exists(dir + "/policy_final.pt")) {
    spdlog::info("experiment: reusing {}", dir);
    return;
  }
  spdlog::info("experiment: collecting PPO data into {}", dir);
  core::ensure_dir(dir);
  core::atomic_write_text(dir + "/config.yaml", config::dump(config::to_yaml(options)));
  rl::PpoLearner learner(options, dir, "experiment");
  const auto plan = rl::plan_levels(options, "experiment");
  int64_t total = 0;
  for (auto f : plan.frames) total += f;
  core::Progress progress("ppo " + std::filesystem::path(dir).filename().string(), total, "frames");
  learner.run(/*resume=*/true, [&](const rl::UpdateStats& s) {
    char extra[96];
    std::snprintf(extra, sizeof extra, "d=%g success %.2f", s.difficulty, s.success_rate);
    progress.update(s.frames, extra);
  });
  progress.finish();
}

rl::ExplorerSourceOptions explorer_options(const MazeExperimentConfig& qs) {
  rl::ExplorerSourceOptions o;
  o.env = qs.env;
  o.env.difficulty = qs.test_difficulty;
  static_cast<rl::ExplorerData&>(o) = qs.explorer;
  o.seed = qs.ppo.seed;
  return o;
}

void run_explorer(const MazeExperimentConfig& qs) {
  const std::string dir = qs.out + "/explorer_lp";
  core::ensure_dir(dir);
  const rl::ExplorerSourceOptions o = explorer_options(qs);
  core::atomic_write_text(dir + "/config.yaml", config::dump(config::to_yaml(o)));
  spdlog::info("experiment: recording the exploring demonstrator into {}", dir);
  rl::record_explorer(o, dir + "/episodes", dir);
}

curricula::LevelSpec level(const std::string& name, const std::string& source, double difficulty) {
  curricula::LevelSpec l;
  l.name = name;
  l.sources = {source};
  l.difficulties = {difficulty};
  l.order = "stage";
  return l;
}

std::vector<std::string> obs_keys_of(const models::CecPolicyOptions& policy) {
  std::vector<std::string> keys;
  for (const auto& o : policy.observations()) keys.push_back(o.key);
  return keys;
}

// The CEC run `name` of the experiment. context_len > 0 replaces the policy's context (memory twice
// as long, training chunks as long).
train::TrainConfig cec_config(const MazeExperimentConfig& qs, const std::string& name,
                              const curricula::CurriculumSpec& curriculum, const curricula::SamplerOptions& sampler,
                              bool cross_episodic, int64_t context_len) {
  train::TrainConfig tc;
  tc.name = name;
  tc.runs_dir = qs.out;
  tc.policy = qs.policy;
  tc.data.curriculum = curriculum;
  tc.data.loader = qs.loader;
  tc.data.loader.set_sampler(sampler);
  tc.data.loader.obs_keys = obs_keys_of(qs.policy);
  if (context_len > 0) {
    tc.policy.txl().context_len(context_len).memory_size(2 * context_len);
    tc.data.loader.chunk_len = context_len;
  }
  tc.train = qs.train;
  tc.train.cross_episodic = cross_episodic;
  train::validate(tc, "experiment " + name);
  return tc;
}

std::string run_cec(const train::TrainConfig& tc) {
  const std::string dir = tc.run_dir();
  const auto done = train::list_checkpoints(dir + "/checkpoints");
  if (!done.empty() && done.back().first >= tc.train.steps_to_train()) {
    spdlog::info("experiment: reusing {}", dir);
    return dir;
  }
  spdlog::info("experiment: training {}", dir);
  train::run_training(tc, /*resume=*/true, config::run_config_yaml(tc), "experiment " + tc.name);
  return dir;
}

// "BC w/ expert data": the last bc_episodes episodes at the test level of whichever RL oracle
// succeeds more often there (the paper's "best performing RL oracle"). Reads the recorded stores.
curricula::CurriculumSpec expert_curriculum(const MazeExperimentConfig& qs) {
  curricula::CurriculumSpec bc;
  bc.name = "experiment expert data";
  bc.data_dir = qs.out;
  std::string expert_store;
  double expert_success = -1;
  for (const char* store : {"ppo_lp/episodes", "ppo_td/episodes"}) {
    auto l = level("expert", store, qs.test_difficulty);
    l.pick = "last";
    l.count = qs.bc_episodes;
    curricula::CurriculumSpec probe = bc;
    probe.levels = {l};
    const auto resolved = curricula::resolve_curriculum(probe, "experiment");
    double wins = 0;
    for (const auto& e : resolved.levels[0].episodes) wins += e.success;
    const double rate = wins / std::max<size_t>(1, resolved.levels[0].episodes.size());
    spdlog::info("experiment: {} last {} episodes at the test level: success {:.3f}", store, qs.bc_episodes, rate);
    if (rate > expert_success) {
      expert_success = rate;
      expert_store = store;
      bc.levels = {l};
    }
  }
  spdlog::info("experiment: BC w/ expert data trains on {}", expert_store);
  return bc;
}

// DT or AT (the job `key` of `method`: dt_md, dt_sd, at_md, at_sd) from the experiment's baseline
// config, on `curriculum`.
baselines::BaselineConfig baseline_config(const MazeExperimentConfig& qs, const std::string& key,
                                          const std::string& method, const curricula::CurriculumSpec& curriculum,
                                          const std::vector<std::string>& obs_keys, int64_t n_actions,
                                          int64_t horizon, int64_t seed) {
  const bool dt = method == baselines::rc::kDtMethod;
  const std::string& file = dt ? qs.dt_config : qs.at_config;
  const std::string field = dt ? "dt_config" : "at_config";
  if (file.empty())
    fail_input("experiment", field, "a `cec train` baseline config (method " + method + ") for method " + key,
               "nothing");
  baselines::BaselineConfig bc = config::load_baseline_config(file, {});
  if (bc.method != method)
    fail_input(file, "method", method + " (it is the experiment's " + field + ")", "'" + bc.method + "'");
  bc.name = key;
  bc.runs_dir = qs.out;
  bc.train.seed = replicate_seed(bc.train.seed, seed);
  bc.data_file.clear();
  bc.data.curriculum = curriculum;
  bc.data.loader.obs_keys = obs_keys;
  auto& dt_options = bc.options<baselines::rc::DtOptions>();
  auto& at_options = bc.options<baselines::rc::AtOptions>();
  auto& model = dt ? dt_options.model : at_options.model;
  auto& optim = dt ? dt_options.optim : at_options.optim;
  model.observations = qs.policy.observations();
  model.encoder = qs.policy.encoder();  // the baseline config's own encoder widths stay
  model.n_actions = n_actions;
  // The sequence capacity follows the task, as the observation shapes do: DT reads one episode of
  // up to `horizon` steps (3 tokens each), AT a chain of up to episodes_max of them (5 tokens each;
  // timesteps counted over the chain in the release's scheme). A smaller config value is raised.
  if (horizon > 0) {
    const int64_t episodes = dt ? 1 : at_options.chain.episodes_max;
    const int64_t tokens = (dt ? 3 : 5) * horizon * episodes;
    const int64_t steps = (!dt && at_options.chain.timesteps == baselines::rc::ChainTimesteps::kChain) ? horizon * episodes : horizon;
    if (model.n_positions < tokens || model.max_ep_len < steps)
      spdlog::info("experiment: {}: n_positions {} -> {}, max_ep_len {} -> {} (horizon {} of the task)", key,
                   model.n_positions, std::max(model.n_positions, tokens), model.max_ep_len,
                   std::max(model.max_ep_len, steps), horizon);
    model.n_positions = std::max(model.n_positions, tokens);
    model.max_ep_len = std::max(model.max_ep_len, steps);
  }
  if (qs.baseline_steps > 0) {
    bc.train.steps = qs.baseline_steps;
    optim.total_steps = qs.baseline_steps;
    optim.warmup_steps = std::min(optim.warmup_steps, std::max<int64_t>(1, qs.baseline_steps / 10));
    bc.train.checkpoint_every = std::min(bc.train.checkpoint_every, qs.baseline_steps);
    bc.train.log_every = std::min(bc.train.log_every, qs.baseline_steps);
  }
  baselines::validate(bc, "experiment " + key + " (from " + file + ")");
  return bc;
}

std::string run_baseline(const baselines::BaselineConfig& bc) {
  const std::string dir = bc.run_dir();
  const auto done = train::list_checkpoints(dir + "/checkpoints");
  if (!done.empty() && done.back().first >= bc.train.steps) {
    spdlog::info("experiment: reusing {}", dir);
    return dir;
  }
  spdlog::info("experiment: training {}", dir);
  baselines::run_baseline_training(bc, /*resume=*/true, config::run_config_yaml(bc), "experiment " + bc.name);
  return dir;
}

// "Context 100" -> "context_100": a run-folder name.
std::string slug(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c))) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!out.empty() && out.back() != '_') out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "variant" : out;
}

std::string format_level(double d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", d);
  return buf;
}

// The table's first row that reads `run`: the runs a config's row may read are the table's (the
// training jobs a replicate can hold and the PPO source agents), of that row's policy kind.
const MethodInfo* table_row_reading(const std::string& run) {
  for (const auto& m : method_infos())
    if (m.run == run) return &m;
  return nullptr;
}

// The table's jobs, then the config's own.
std::vector<JobInfo> all_jobs(const MazeExperimentConfig& qs) {
  std::vector<JobInfo> jobs = job_infos();
  jobs.insert(jobs.end(), qs.jobs.begin(), qs.jobs.end());
  return jobs;
}

bool is_config_job(const MazeExperimentConfig& qs, const std::string& run) {
  return std::any_of(qs.jobs.begin(), qs.jobs.end(), [&](const JobInfo& j) { return j.run == run; });
}

// A config's row as a row of the table (its run was checked by plan_maze_experiment): of the
// table's row reading the run, or a training run of the config's own jobs.
MethodInfo row_info(const ExtraRow& r) {
  const MethodInfo* reading = table_row_reading(r.run);
  const eval::PolicyKind kind = reading ? reading->kind : eval::PolicyKind::kTrained;
  return {r.key, r.label, false, r.in_probes, "", r.run, kind, r.reset_each_episode, r.sequencing};
}

// The row of `key` (the table's, then the config's rows); nullptr for a key the runner does not
// know.
std::optional<MethodInfo> find_method(const MazeExperimentConfig& qs, const std::string& key) {
  for (const auto& m : method_infos())
    if (key == m.key) return m;
  for (const auto& r : qs.rows)
    if (key == r.key) return row_info(r);
  return std::nullopt;
}

// A curriculum of a replicate (learning progress or task difficulty, as its SequenceLayout builds
// it) and the sampler its sequences use.
struct PlannedData {
  curricula::CurriculumSpec curriculum;
  curricula::SamplerOptions sampler;
};

PlannedData lp_data(const MazeExperimentConfig& qs) {
  PlannedData d;
  d.curriculum.name = "experiment learning progress";
  d.curriculum.data_dir = qs.out;
  if (qs.lp_source == LpSource::kExplorer) {
    // One world's first lp_sequence_episodes episodes per sequence: windows aligned to the worlds.
    auto l = level("explorer worlds", "explorer_lp/episodes", qs.test_difficulty);
    d.sampler = {qs.lp_sequence_episodes, qs.lp_sequence_episodes, false, true, false, qs.explorer.episodes_per_world};
    d.curriculum.levels = {l};
    return d;
  }
  auto l = level("learning progress", "ppo_lp/episodes", qs.test_difficulty);
  l.pick = "even";
  l.count = qs.lp_episodes;
  if (qs.layout == SequenceLayout::kRelease) {
    d.sampler = {qs.lp_sequence_episodes, qs.lp_sequence_episodes, false, true, false};
  } else {
    l.split = qs.lp_sequence_episodes;
    d.sampler = {1, 1, false, false, false};
  }
  d.curriculum.levels = {l};
  return d;
}

PlannedData td_data(const MazeExperimentConfig& qs, const std::vector<double>& levels, int64_t per_level) {
  PlannedData d;
  d.curriculum.name = "experiment task difficulty";
  d.curriculum.data_dir = qs.out;
  const bool release = qs.layout == SequenceLayout::kRelease;
  for (double diff : levels) {
    auto l = level("difficulty " + format_level(diff), "ppo_td/episodes", diff);
    l.pick = release ? "even" : "last";
    l.count = per_level;
    d.curriculum.levels.push_back(l);
  }
  d.sampler = {1, qs.td_c_max, release, release, false};
  return d;
}

// Runs fn(i) for i in [0, n) on `workers` threads (one LibTorch thread each); after a failure no
// new item starts, and the first error is rethrown once the running ones end.
void run_pool(size_t n, int workers, const std::function<void(size_t)>& fn) {
  const int threads = core::compute_threads();
  core::set_compute_threads(std::max(1, threads / std::max(1, workers)));
  std::atomic<bool> failed{false};
  try {
    core::ThreadPool pool(std::max(1, workers));  // the caller is one of them
    pool.parallel_for(static_cast<int64_t>(n), [&](int64_t i) {
      if (failed) return;
      try {
        fn(static_cast<size_t>(i));
      } catch (...) {
        failed = true;
        throw;
      }
    });
  } catch (...) {
    core::set_compute_threads(threads);
    throw;
  }
  core::set_compute_threads(threads);
}

Replicate plan_replicate(const MazeExperimentConfig& base, int64_t seed, const std::vector<std::string>& methods,
                         const std::string& where, int64_t n_actions, int64_t horizon) {
  MazeExperimentConfig qs = base;
  qs.out = base.out + "/seed_" + std::to_string(seed);
  qs.ppo.seed = static_cast<uint64_t>(replicate_seed(static_cast<int64_t>(base.ppo.seed), seed));
  qs.train.seed = replicate_seed(base.train.seed, seed);
  qs.loader.seed = replicate_seed(base.loader.seed, seed);
  qs.eval.seed = static_cast<uint64_t>(replicate_seed(static_cast<int64_t>(base.eval.seed), seed));
  // A training job is planned when a chosen row evaluates its run.
  auto needs = [&](const std::string& run) {
    return std::any_of(methods.begin(), methods.end(),
                       [&](const std::string& k) { return find_method(qs, k)->run == run; });
  };
  const std::vector<std::string> obs_keys = obs_keys_of(qs.policy);

  // 1. Source agents.
  rl::PpoOptions lp = qs.ppo;
  lp.env = qs.env;
  lp.env.difficulty = qs.test_difficulty;
  lp.levels.clear();
  lp.frames_per_level.clear();
  lp.total_frames = qs.lp_frames;
  rl::PpoOptions td = lp;
  td.levels = qs.train_levels;
  td.levels.push_back(qs.test_difficulty);
  td.frames_per_level.assign(td.levels.size(), qs.td_frames_per_level);
  td.seed = lp.seed + 1;
  rl::validate(lp, where + " (ppo_lp)");
  rl::validate(td, where + " (ppo_td)");
  if (qs.lp_source == LpSource::kExplorer) rl::validate(explorer_options(qs), where + " (explorer)");

  // 2. CEC and the baselines (their configs are built and checked before anything runs).
  const PlannedData lp_planned = lp_data(qs);
  // Single-difficulty data (DT/AT SD): the learning-progress episodes as one level (AT's chains stay in a level).
  curricula::CurriculumSpec sd_curriculum = lp_planned.curriculum;
  sd_curriculum.name = "experiment single difficulty";
  sd_curriculum.levels[0].split = 1;
  const PlannedData td_planned = td_data(qs, qs.train_levels, qs.td_episodes_per_level);

  std::vector<TrainingJob> jobs;
  auto cec_job = [&](const std::string& name, const PlannedData& d, bool cross_episodic, int64_t context_len) {
    const train::TrainConfig tc = cec_config(qs, name, d.curriculum, d.sampler, cross_episodic, context_len);
    jobs.push_back({name, tc.data, [tc] { return run_cec(tc); }});
  };
  // A job's task-difficulty or learning-progress data (single difficulty is DT's and AT's
  // sd_curriculum, refused for CEC by plan_maze_experiment; the expert's episodes are chosen when
  // its job runs).
  auto planned = [&](JobData data) -> const PlannedData& {
    return data == JobData::kTaskDifficulty ? td_planned : lp_planned;
  };
  // The table's jobs: CEC's first (then the variants'), the baselines' after them.
  const std::vector<JobInfo> jobs_of_plan = all_jobs(qs);
  for (const auto& job : jobs_of_plan) {
    if (job.method != models::kCecMethod || !needs(job.run)) continue;
    if (job.data != JobData::kExpert) {
      cec_job(job.run, planned(job.data), job.cross_episodic, 0);
      continue;
    }
    // The expert's store is chosen when the job runs (it reads the recorded stores); C distinct
    // random episodes of the one level, as before the layouts (BC's memory is wiped per episode).
    const curricula::SamplerOptions bc_sampler{1, qs.td_c_max, false, false, false};
    const std::string name = job.run;
    const bool cross = job.cross_episodic;
    const auto checked = cec_config(qs, name, lp_planned.curriculum, bc_sampler, cross, 0);  // checks the options now
    jobs.push_back({name, checked.data, [qs, bc_sampler, name, cross] {
                      return run_cec(cec_config(qs, name, expert_curriculum(qs), bc_sampler, cross, 0));
                    }});
  }
  std::vector<std::string> variant_runs;  // run name of each td_variant
  for (const auto& v : qs.td_variants) {
    const bool same = (v.levels.empty() || v.levels == qs.train_levels) &&
                      (v.episodes_per_level == 0 || v.episodes_per_level == qs.td_episodes_per_level) &&
                      (v.context_len == 0 || v.context_len == qs.policy.txl().context_len());
    if (same) {
      if (std::none_of(jobs.begin(), jobs.end(), [](const TrainingJob& j) { return j.name == "cec_td"; }))
        cec_job("cec_td", td_planned, true, 0);
      variant_runs.push_back("cec_td");
      continue;
    }
    const std::string name = "cec_td_" + slug(v.row);
    cec_job(name,
            td_data(qs, v.levels.empty() ? qs.train_levels : v.levels,
                    v.episodes_per_level > 0 ? v.episodes_per_level : qs.td_episodes_per_level),
            true, v.context_len);
    variant_runs.push_back(name);
  }
  for (const auto& job : jobs_of_plan) {
    if (job.method == models::kCecMethod || !needs(job.run)) continue;
    const auto& curriculum = job.data == JobData::kSingleDifficulty ? sd_curriculum : planned(job.data).curriculum;
    const baselines::BaselineConfig bc =
        baseline_config(qs, job.run, job.method, curriculum, obs_keys, n_actions, horizon, seed);
    jobs.push_back({job.run, bc.data, [bc] { return run_baseline(bc); }});
  }
  Replicate r;
  r.seed = seed;
  r.config = qs;
  r.lp = lp;
  r.td = td;
  r.jobs = std::move(jobs);
  r.variant_runs = variant_runs;
  return r;
}

}  // namespace

ExperimentPlan plan_maze_experiment(MazeExperimentConfig qs, const std::string& where) {
  // The config's jobs: a run folder of their own, CEC or a return-conditioned baseline, a curriculum
  // the method can train on.
  for (size_t i = 0; i < qs.jobs.size(); ++i) {
    const JobInfo& j = qs.jobs[i];
    const std::string at = "jobs[" + std::to_string(i) + "]";
    bool taken = table_row_reading(j.run) != nullptr || j.run.rfind("cec_td_", 0) == 0;
    for (size_t k = 0; k < i; ++k) taken = taken || qs.jobs[k].run == j.run;
    const bool name_ok = !j.run.empty() && j.run.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") ==
                                               std::string::npos;
    if (!name_ok || taken)
      fail_input(where, at + ".run",
                 "a run folder name of lower-case letters, digits and '_' that no other job has (nor cec_td_*, the "
                 "td_variants' runs)",
                 "'" + j.run + "'");
    const bool cec = j.method == models::kCecMethod;
    if (!cec && j.method != baselines::rc::kDtMethod && j.method != baselines::rc::kAtMethod)
      fail_input(where, at + ".method", "one of: cec, dt, at (the methods the runner trains)", "'" + j.method + "'");
    if (!cec && j.data == JobData::kExpert)
      fail_input(where, at + ".data", "task_difficulty, learning_progress or single_difficulty for method " + j.method,
                 "expert (BC w/ expert data is a CEC job)");
    // Single difficulty is the return-conditioned baselines' data (the learning-progress episodes as
    // one level, AT's chains inside it); CEC's own sequences of those episodes are learning_progress.
    if (cec && j.data == JobData::kSingleDifficulty)
      fail_input(where, at + ".data", "task_difficulty, learning_progress or expert for method cec",
                 "single_difficulty (DT's and AT's data; CEC on those episodes is learning_progress)");
    if (!cec && !j.cross_episodic)
      fail_input(where, at + ".cross_episodic", "true for method " + j.method + " (a CEC job's switch)", "false");
  }
  // The config's rows: a key of their own, a label, a run a replicate can hold.
  for (size_t i = 0; i < qs.rows.size(); ++i) {
    const ExtraRow& r = qs.rows[i];
    const std::string at = "rows[" + std::to_string(i) + "]";
    bool taken = r.key == "all";
    for (const auto& m : method_infos()) taken = taken || m.key == r.key;
    for (size_t j = 0; j < i; ++j) taken = taken || qs.rows[j].key == r.key;
    if (r.key.empty() || taken) fail_input(where, at + ".key", "a key no other row has (nor all)", "'" + r.key + "'");
    if (r.label.empty()) fail_input(where, at + ".label", "the row's label", "nothing");
    if (!table_row_reading(r.run) && !is_config_job(qs, r.run)) {
      std::string choices;
      for (const auto& m : method_infos())
        if (table_row_reading(m.run) == &m) choices += (choices.empty() ? "" : ", ") + m.run;
      for (const auto& j : qs.jobs) choices += ", " + j.run;
      fail_input(where, at + ".run", "one of: " + choices, "'" + r.run + "'");
    }
  }
  // The methods, checked and expanded ("all": every one of the table, in its order).
  std::vector<std::string> methods;
  {
    std::string allowed = "all";
    for (const auto& m : method_infos()) allowed += ", " + m.key;
    for (const auto& r : qs.rows) allowed += ", " + r.key;
    for (const auto& key : qs.methods) {
      if (key == "all") {
        for (const auto& m : method_infos())
          if (m.in_all) methods.push_back(m.key);
        continue;
      }
      if (!find_method(qs, key)) fail_input(where, "methods", "a list of: " + allowed, "'" + key + "'");
      methods.push_back(key);
    }
    std::vector<std::string> unique;
    for (const auto& k : methods)
      if (std::find(unique.begin(), unique.end(), k) == unique.end()) unique.push_back(k);
    methods = unique;
    if (methods.empty() && qs.td_variants.empty() && qs.generalisation.empty())
      fail_input(where, "methods", "at least one method (or a td_variant / generalisation probe)", "none");
  }
  for (size_t i = 0; i < qs.td_variants.size(); ++i) {
    const auto& v = qs.td_variants[i];
    const std::string at = "td_variants[" + std::to_string(i) + "]";
    if (v.row.empty()) fail_input(where, at + ".row", "the variant's table row, e.g. Medium", "nothing");
    for (double d : v.levels)
      if (std::find(qs.train_levels.begin(), qs.train_levels.end(), d) == qs.train_levels.end())
        fail_input(where, at + ".levels", "a subset of train_levels", format_level(d));
    if (v.sequencing == eval::SequencingMode::kNone)
      fail_input(where, at + ".sequencing", "fixed or auto", "'none'");
  }
  for (size_t i = 0; i < qs.generalisation.size(); ++i)
    if (qs.generalisation[i].setting.empty())
      fail_input(where, "generalisation[" + std::to_string(i) + "].setting", "the probe's table column", "nothing");
  if (qs.seeds.empty()) fail_input(where, "seeds", "at least one training seed", "none");
  for (size_t i = 0; i < qs.seeds.size(); ++i) {
    if (qs.seeds[i] < 0) fail_input(where, "seeds[" + std::to_string(i) + "]", "a seed >= 0", std::to_string(qs.seeds[i]));
    for (size_t j = 0; j < i; ++j)
      if (qs.seeds[j] == qs.seeds[i])
        fail_input(where, "seeds", "distinct seeds", std::to_string(qs.seeds[i]) + " twice");
  }
  if (qs.lp_source == LpSource::kExplorer) {
    // The positive control trains and evaluates the learning-progress rows only (CEC's runs on
    // the explorer's episodes).
    auto on_explorer = [](const MethodInfo& m) { return m.run == "cec_lp" || m.run == "cec_lp_no_cross_episodic"; };
    std::string allowed;
    for (const auto& m : method_infos())
      if (on_explorer(m)) allowed += (allowed.empty() ? "" : ", ") + m.key;
    for (const auto& k : methods)
      if (!on_explorer(*find_method(qs, k)))
        fail_input(where, "methods", "with lp_source: explorer, a list of: " + allowed, "'" + k + "'");
    if (!qs.td_variants.empty() || !qs.generalisation.empty())
      fail_input(where, qs.td_variants.empty() ? "generalisation" : "td_variants",
                 "none with lp_source: explorer (no task-difficulty models)", "a list");
    if (qs.lp_sequence_episodes < 1 || qs.lp_sequence_episodes > qs.explorer.episodes_per_world)
      fail_input(where, "lp_sequence_episodes",
                 "1 .. explorer.episodes_per_world (" + std::to_string(qs.explorer.episodes_per_world) + ")",
                 std::to_string(qs.lp_sequence_episodes));
  } else if (qs.eval.prompt_episodes > 0) {
    fail_input(where, "eval.prompt_episodes", "0 unless lp_source is explorer (the prompt's teacher)",
               std::to_string(qs.eval.prompt_episodes));
  } else if (qs.lp_sequence_episodes < 1 || qs.lp_sequence_episodes > qs.lp_episodes) {
    fail_input(where, "lp_sequence_episodes", "1 .. lp_episodes (" + std::to_string(qs.lp_episodes) + ")",
               std::to_string(qs.lp_sequence_episodes));
  }
  if (qs.td_c_max < 1) fail_input(where, "td_c_max", "at least 1", std::to_string(qs.td_c_max));

  // The policy's observation shapes and action count follow the env (e.g. Watermaze: 15 actions).
  int64_t n_actions = 0, horizon = 0;
  {
    envs::maze::MazeEnvOptions env = qs.env;
    env.difficulty = qs.test_difficulty;
    const auto probe = envs::maze::make_env(env, where + " env");
    const auto& spec = probe->spec();
    check(!spec.action.continuous(), where + ": maze actions are discrete");
    n_actions = spec.action.num_actions;
    horizon = spec.horizon;
    auto observations = qs.policy.observations();
    for (auto& o : observations) {
      const int f = spec.field(o.key);
      if (f < 0) fail_input(where, "policy.observations", std::string("keys the env gives (") + core::enum_name(qs.env.observation) + " view)", "'" + o.key + "'");
      o.shape = spec.observations[f].shape;
    }
    qs.policy.observations(observations);
    qs.policy.categorical().n_actions(n_actions);
  }
  qs.eval.validate(where);

  ExperimentPlan plan;
  plan.config = qs;
  plan.where = where;
  plan.methods = methods;
  plan.n_actions = n_actions;
  plan.horizon = horizon;
  for (int64_t seed : qs.seeds) plan.replicates.push_back(plan_replicate(qs, seed, methods, where, n_actions, horizon));
  return plan;
}

std::string describe_plan(const ExperimentPlan& p) {
  const Replicate& r = p.replicates.front();
  std::string s = p.where + ": valid. Layout " + core::enum_name(p.config.layout) + ", seeds";
  for (const auto& rep : p.replicates) s += " " + std::to_string(rep.seed);
  s += " (each in " + p.config.out + "/seed_<s>). ";
  if (p.config.lp_source == LpSource::kExplorer) {
    s += "Source: explorer_lp (the exploring demonstrator, " + std::to_string(p.config.explorer.worlds) + " worlds x " +
         std::to_string(p.config.explorer.episodes_per_world) + " episodes at " + format_level(p.config.test_difficulty) +
         "; no PPO). Training runs:";
  } else {
    s += "Source agents: ppo_lp (" + std::to_string(r.lp.total_frames) + " frames at " +
         format_level(p.config.test_difficulty) + "), ppo_td (levels";
    for (double d : r.td.levels) s += " " + format_level(d);
    s += "). Training runs:";
  }
  for (const auto& j : r.jobs) s += " " + j.name;
  s += ". Evaluations: " + std::to_string(p.config.main_evaluation ? p.methods.size() : 0) + " main rows, " +
       std::to_string(p.config.generalisation.size()) + " probes, " + std::to_string(p.config.td_variants.size()) +
       " variants, per seed.";
  return s;
}

namespace {

// What one evaluation row plays: which policy, how its memory is kept, which sequencing.
struct Method {
  std::string key, label;
  eval::PolicyKind kind;
  std::string path;
  std::optional<bool> reset_each_episode;  // unset: the policy's own rule (PPO, DT, AT)
  eval::SequencingMode sequencing;
  std::vector<double> levels;
};

Method method_of(const MazeExperimentConfig& qs, const std::map<std::string, std::string>& dirs,
                 const std::string& key) {
  const MethodInfo m = *find_method(qs, key);  // keys were checked by plan_maze_experiment
  const std::string path = m.kind == eval::PolicyKind::kPpo ? qs.out + "/" + m.run : dirs.at(m.run);
  // A sequenced test run walks the train levels (the task-difficulty rows).
  return {key, m.label, m.kind, path, m.reset_each_episode, m.sequencing,
          m.sequencing != eval::SequencingMode::kNone ? qs.train_levels : std::vector<double>{}};
}

// One evaluated row of one replicate: the result and its evaluation folder.
struct Evaluated {
  eval::MethodResult result;
  std::string folder;
};

Evaluated evaluate(const Replicate& rep, const Method& m, const std::string& eval_name,
                   const envs::maze::MazeEnvOptions& env, double test_difficulty, const std::string& setting) {
  const MazeExperimentConfig& qs = rep.config;
  eval::EvalConfig ec;
  ec.name = eval_name;
  ec.runs_dir = qs.out;
  ec.policy = m.kind;
  ec.reset_each_episode = m.reset_each_episode;
  ec.label = m.label;
  ec.setting = setting;
  ec.training_seed = rep.seed;
  ec.env = env;
  ec.env.difficulty = test_difficulty;
  ec.eval = qs.eval;
  if (qs.eval.prompt_episodes > 0) ec.prompt_teacher = "explorer";  // lp_source explorer only (checked)
  ec.eval.sequencing.mode = m.sequencing;
  ec.eval.sequencing.levels = m.sequencing == eval::SequencingMode::kNone ? std::vector<double>{} : m.levels;
  ec.eval.sequencing.test_difficulty = test_difficulty;
  // Evaluations resume like the other stages (evaluation_reuse.h, docs/quickstart.md).
  const std::string dir = qs.out + "/" + ec.name;
  bool reused = false;
  const eval::MethodResult row = evaluate_config(ec, m.path, dir, true, true, &reused);
  if (reused) spdlog::info("experiment: reusing {}", dir);
  spdlog::info("experiment: seed {}: {}{}: {:.1f} +- {:.1f}", rep.seed, m.label, setting.empty() ? "" : " on " + setting,
               100 * row.paper_score().mean, 100 * row.paper_score().std);
  return {row, dir};
}

// One table of the experiment: its rows (method keys and labels) and, per replicate, the results.
struct SeedTable {
  std::string title;  // empty: the main table
  std::vector<std::string> keys, labels;
  std::vector<std::vector<Evaluated>> per_seed;  // [replicate][row]
};

std::vector<double> column(const SeedTable& t, size_t row, bool plain) {
  std::vector<double> v;
  for (const auto& seed_rows : t.per_seed) {
    const auto& r = seed_rows[row].result;
    v.push_back(plain ? r.plain.mean : r.paper_score().mean);
  }
  return v;
}

// The markdown of one table over seeds: mean over seeds of each seed's score (the mean over its
// runs), the 95% t-interval over seeds, per row.
std::string seed_table_markdown(const SeedTable& t) {
  std::string s = "| Method | Score % (paper's rule), mean over seeds [95% CI] | Rule | Plain success % [95% CI] | "
                  "Seeds | Runs per seed |\n|---|---|---|---|---|---|\n";
  for (size_t r = 0; r < t.labels.size(); ++r) {
    const auto& first = t.per_seed.front()[r].result;
    s += "| " + t.labels[r] + " | " + eval::format_interval_pct(eval::interval_over_seeds(column(t, r, false))) +
         " | " + (first.scored_by_window ? "window" : "plain") + " | " +
         eval::format_interval_pct(eval::interval_over_seeds(column(t, r, true))) + " | " +
         std::to_string(t.per_seed.size()) + " | " + std::to_string(first.runs) + " |\n";
  }
  return s;
}

// Paired differences (same seed, same data, same evaluation seed) of each CEC row to its ablation
// under both protocols and to BC w/ expert data, on the paper's-rule score and on plain success.
std::string paired_markdown(const SeedTable& t) {
  const std::vector<std::pair<const char*, const char*>> pairs{
      {"td_fixed", "td_no_cross"}, {"td_fixed", "td_no_cross_kept"}, {"td_auto", "td_no_cross"},
      {"td_auto", "td_no_cross_kept"}, {"lp", "lp_no_cross"}, {"lp", "lp_no_cross_kept"},
      {"td_fixed", "bc_expert"}, {"td_auto", "bc_expert"}, {"lp", "bc_expert"}};
  auto index = [&](const char* key) -> int {
    for (size_t i = 0; i < t.keys.size(); ++i)
      if (t.keys[i] == key) return static_cast<int>(i);
    return -1;
  };
  std::string s;
  for (const auto& [a, b] : pairs) {
    const int ia = index(a), ib = index(b);
    if (ia < 0 || ib < 0) continue;
    const auto score = eval::paired_difference(column(t, ia, false), column(t, ib, false), "paired difference");
    const auto plain = eval::paired_difference(column(t, ia, true), column(t, ib, true), "paired difference");
    s += "| " + t.labels[ia] + " − " + t.labels[ib] + " | " + eval::format_interval_pct(score, true) + " | " +
         eval::format_interval_pct(plain, true) + " | " + std::to_string(score.n) + " |\n";
  }
  if (s.empty()) return s;
  return "| Paired difference (same seed) | Score (paper's rules) [95% CI], points | Plain success [95% CI], points "
         "| Seeds |\n|---|---|---|---|\n" +
         s;
}

// The rows whose memory matters (CEC rows, their ablations, the memory-wiped diagnostics): the
// quarter table and the in-context curves show them.
bool memory_row(const std::string& key) { return key.rfind("td", 0) == 0 || key.rfind("lp", 0) == 0; }

// Plain success of `row` by part of the test run, [part][seed] (each seed's episodes.csv read once).
std::vector<std::vector<double>> success_by_part_over_seeds(const SeedTable& t, size_t row, int parts) {
  std::vector<std::vector<double>> out(parts);
  for (const auto& seed_rows : t.per_seed) {
    const auto p = eval::success_by_part(seed_rows[row].folder + "/episodes.csv", parts);
    for (int i = 0; i < parts; ++i) out[i].push_back(p[i]);
  }
  return out;
}

// Plain success by quarter of the test run for the memory rows, mean over seeds.
std::string quarters_markdown(const SeedTable& t) {
  std::string s;
  for (size_t r = 0; r < t.keys.size(); ++r) {
    if (!memory_row(t.keys[r])) continue;
    const auto quarters = success_by_part_over_seeds(t, r, 4);
    s += "| " + t.labels[r];
    char buf[32];
    for (const auto& q : quarters) {
      std::snprintf(buf, sizeof buf, " | %.2f", eval::interval_over_seeds(q).mean);
      s += buf;
    }
    s += " |\n";
  }
  if (s.empty()) return s;
  return "| Plain success by quarter of the test run (mean over seeds and runs) | 1st | 2nd | 3rd | 4th |\n"
         "|---|---|---|---|---|\n" +
         s;
}

// The ceiling the memory rows can learn: the demonstrator's own success by episode of a world,
// from each replicate's recording, mean over seeds with a 95% interval.
std::string explorer_markdown(const MazeExperimentConfig& qs, const std::vector<Replicate>& reps) {
  const int64_t K = qs.explorer.episodes_per_world;
  std::vector<std::vector<double>> per_seed;
  for (const auto& r : reps)
    per_seed.push_back(rl::summarise_explorer_store(r.config.out + "/explorer_lp/episodes", K).success_by_world_episode);
  std::string s = qs.explorer.keep_world
                      ? "Exploring demonstrator (the training data; it remembers the goal across a world's episodes), "
                        "success by episode of a world, mean over seeds [95% interval]:\n\n| episode of the world |"
                      : "Exploring demonstrator (the training data; keep_world false: every episode on its own world), "
                        "success by position in a block of episodes, mean over seeds [95% interval]:\n\n| episode of the block |";
  for (int64_t k = 0; k < K; ++k) s += " " + std::to_string(k + 1) + " |";
  s += "\n|---|";
  for (int64_t k = 0; k < K; ++k) s += "---|";
  s += "\n| success |";
  for (int64_t k = 0; k < K; ++k) {
    std::vector<double> v;
    for (const auto& p : per_seed) v.push_back(p[static_cast<size_t>(k)]);
    const auto ci = eval::interval_over_seeds(v);
    char cell[64];
    if (v.size() > 1)
      std::snprintf(cell, sizeof cell, " %.2f [%.2f, %.2f] |", ci.mean, ci.lo, ci.hi);
    else
      std::snprintf(cell, sizeof cell, " %.2f |", ci.mean);
    s += cell;
  }
  return s + "\n";
}

// The held-out NLL per episode of a training sequence (the trainer's val_loss_by_episode.csv of
// each CEC run, mean over seeds): teacher-forced, does a model predict later episodes better
// than the first, and better than its ablation? Empty when no run has the file.
std::string heldout_by_episode_markdown(const std::vector<Replicate>& reps,
                                        const std::vector<std::map<std::string, std::string>>& dirs) {
  std::vector<std::string> rows;
  std::vector<std::vector<std::vector<double>>> values;  // [row][episode][seed]
  for (const auto& job : reps.front().jobs) {
    std::vector<std::vector<double>> by_episode;
    bool everywhere = true;
    for (size_t r = 0; r < reps.size(); ++r) {
      const auto it = dirs[r].find(job.name);
      const std::string file = it == dirs[r].end() ? "" : it->second + "/val_loss_by_episode.csv";
      if (file.empty() || !core::file_exists(file)) {
        everywhere = false;
        break;
      }
      std::istringstream in(core::read_text(file));
      std::string line;
      std::getline(in, line);  // header
      while (std::getline(in, line)) {
        size_t e = 0;
        double steps = 0, loss = 0;
        if (std::sscanf(line.c_str(), "%zu,%lf,%lf", &e, &steps, &loss) != 3) continue;
        if (by_episode.size() <= e) by_episode.resize(e + 1);
        by_episode[e].push_back(loss);
      }
    }
    if (!everywhere || by_episode.empty()) continue;
    rows.push_back(job.name);
    values.push_back(by_episode);
  }
  if (rows.empty()) return "";
  size_t cols = 0;
  for (const auto& v : values) cols = std::max(cols, v.size());
  cols = std::min<size_t>(cols, 9);
  std::string s = "| Held-out NLL by episode of a training sequence (teacher-forced, mean over seeds) |";
  for (size_t e = 0; e < cols; ++e) s += " " + std::to_string(e + 1) + " |";
  s += "\n|---|";
  for (size_t e = 0; e < cols; ++e) s += "---|";
  s += "\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    s += "| " + rows[i] + " |";
    for (size_t e = 0; e < cols; ++e) {
      if (e >= values[i].size() || values[i][e].size() != reps.size()) {
        s += " |";
        continue;
      }
      double m = 0;
      for (double x : values[i][e]) m += x / static_cast<double>(values[i][e].size());
      char cell[32];
      std::snprintf(cell, sizeof cell, " %.3f |", m);
      s += cell;
    }
    s += "\n";
  }
  return s;
}

// The in-context improvement curves: plain success by tenth of the test run (test-episode index on
// x; fewer parts for runs of fewer than 10 test episodes) for the memory rows, mean over seeds with
// a 95% t-interval band. Nothing to draw: false.
bool write_incontext_chart(const SeedTable& t, const std::string& title, int test_episodes, const std::string& path) {
  const int parts = std::max(1, std::min(10, test_episodes));
  core::LineChart chart;
  chart.title = title;
  chart.x_label = "test episode (middle of each tenth of the run)";
  chart.y_label = "plain success % (mean over seeds; band: 95% t-interval)";
  chart.y_min = 0;
  chart.y_max = 100;
  for (size_t r = 0; r < t.keys.size(); ++r) {
    if (!memory_row(t.keys[r])) continue;
    const auto per_part = success_by_part_over_seeds(t, r, parts);
    core::LineChart::Series s;
    s.label = t.labels[r];
    s.dashed = t.keys[r].find("no_cross") != std::string::npos || t.keys[r].find("wiped") != std::string::npos;
    for (int i = 0; i < parts; ++i) {
      const auto ci = eval::interval_over_seeds(per_part[i]);
      s.x.push_back((i + 0.5) * test_episodes / parts);
      s.y.push_back(100 * ci.mean);
      s.error.push_back(ci.n >= 2 ? 100 * ci.half_width() : std::nan(""));
    }
    chart.series.push_back(s);
  }
  if (chart.series.empty()) return false;
  core::write_chart(chart, path);
  return true;
}

}  // namespace

void run_maze_experiment(const ExperimentPlan& plan) {
  const MazeExperimentConfig& qs = plan.config;
  const auto& methods = plan.methods;
  const auto& reps = plan.replicates;
  const auto t0 = std::chrono::steady_clock::now();
  auto stage_done = [&, last = t0](const char* stage) mutable {
    const auto now = std::chrono::steady_clock::now();
    spdlog::info("experiment: {} done in {:.1f} min ({:.1f} min in all)", stage,
                 std::chrono::duration<double>(now - last).count() / 60.0,
                 std::chrono::duration<double>(now - t0).count() / 60.0);
    last = now;
  };
  core::ensure_dir(qs.out);
  core::atomic_write_text(qs.out + "/config.yaml", config::dump(config::to_yaml(qs)));
  for (const auto& r : reps) {
    core::ensure_dir(r.config.out);
    core::atomic_write_text(r.config.out + "/config.yaml", config::dump(config::to_yaml(r.config)));
  }

  // 1. Source agents: small networks, one LibTorch thread each, two side by side on the two cores
  // (faster than both threads for one agent after the other).
  {
    std::vector<std::function<void()>> sources;
    for (const auto& r : reps) {
      if (r.config.lp_source == LpSource::kExplorer) {
        sources.push_back([&r] { run_explorer(r.config); });
        continue;
      }
      sources.push_back([&r] { run_ppo(r.td, r.config.out + "/ppo_td"); });
      sources.push_back([&r] { run_ppo(r.lp, r.config.out + "/ppo_lp"); });
    }
    run_pool(sources.size(), 2, [&](size_t i) { sources[i](); });
  }
  stage_done("1. source agents");

  // 2. Imitation: every replicate's runs, imitation_parallel side by side.
  std::vector<std::map<std::string, std::string>> dirs(reps.size());  // job name -> run folder
  {
    std::vector<std::pair<size_t, const TrainingJob*>> all;
    for (size_t r = 0; r < reps.size(); ++r)
      for (const auto& j : reps[r].jobs) all.push_back({r, &j});
    std::mutex mutex;
    run_pool(all.size(), qs.imitation_parallel, [&](size_t i) {
      const std::string dir = all[i].second->run();
      std::lock_guard<std::mutex> lock(mutex);
      dirs[all[i].first][all[i].second->name] = dir;
    });
  }
  stage_done("2. imitation training");

  // 3. Evaluation. The main rows, then each generalisation probe, then the task-difficulty variants.
  std::vector<SeedTable> tables;
  if (qs.main_evaluation && !methods.empty()) {
    SeedTable t;
    for (const auto& key : methods) {
      t.keys.push_back(key);
      t.labels.push_back(find_method(qs, key)->label);
    }
    for (size_t r = 0; r < reps.size(); ++r) {
      std::vector<Evaluated> rows;
      for (const auto& key : methods)
        rows.push_back(evaluate(reps[r], method_of(reps[r].config, dirs[r], key), "eval_" + key, reps[r].config.env,
                                qs.test_difficulty, qs.setting));
      t.per_seed.push_back(rows);
    }
    tables.push_back(t);
  }
  for (const Probe& probe : qs.generalisation) {
    envs::maze::MazeEnvOptions env = qs.env;
    if (!probe.task.empty()) env.task = probe.task;
    if (probe.action_repeat > 0) env.action_repeat = probe.action_repeat;
    const double d = probe.test_difficulty >= 0 ? probe.test_difficulty : qs.test_difficulty;
    SeedTable t;
    t.title = probe.setting;
    // The paper's generalisation rows: one task-difficulty agent (fixed sequencing), no ablations.
    for (const auto& key : methods) {
      const MethodInfo m = *find_method(qs, key);  // keys were checked by plan_maze_experiment
      if (!m.in_probes) continue;
      t.keys.push_back(key);
      t.labels.push_back(m.probe_label.empty() ? m.label : m.probe_label);
    }
    for (size_t r = 0; r < reps.size(); ++r) {
      std::vector<Evaluated> rows;
      for (size_t k = 0; k < t.keys.size(); ++k) {
        Method m = method_of(reps[r].config, dirs[r], t.keys[k]);
        m.label = t.labels[k];
        rows.push_back(evaluate(reps[r], m, "eval_" + slug(probe.setting) + "_" + t.keys[k], env, d, probe.setting));
      }
      t.per_seed.push_back(rows);
    }
    tables.push_back(t);
  }
  if (!qs.td_variants.empty()) {
    SeedTable t;
    t.title = "Task-difficulty variants";
    for (const auto& v : qs.td_variants) {
      t.keys.push_back("variant");
      t.labels.push_back(v.row);
    }
    for (size_t r = 0; r < reps.size(); ++r) {
      std::vector<Evaluated> rows;
      for (size_t i = 0; i < qs.td_variants.size(); ++i) {
        const TdVariant& v = qs.td_variants[i];
        const Method m{"variant", v.row, eval::PolicyKind::kTrained, dirs[r].at(reps[r].variant_runs[i]), false, v.sequencing,
                       v.levels.empty() ? qs.train_levels : v.levels};
        rows.push_back(evaluate(reps[r], m, "eval_" + reps[r].variant_runs[i] + "_" + core::enum_name(v.sequencing), qs.env,
                                qs.test_difficulty, qs.setting));
      }
      t.per_seed.push_back(rows);
    }
    tables.push_back(t);
  }
  stage_done("3. evaluation");

  // 4. Reports: each replicate's own table (mean ± std over its runs), then the table over seeds.
  const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 60.0;
  char header[512];
  std::snprintf(header, sizeof header,
                "# %s on the re-created %s (CPU scale)\n\n"
                "Task: %s, %s view, test level %g, train levels",
                qs.title.c_str(), qs.env.task.c_str(), qs.env.task.c_str(), core::enum_name(qs.env.observation),
                qs.test_difficulty);
  std::string levels;
  for (double d : qs.train_levels) levels += " " + format_level(d);
  if (qs.lp_source == LpSource::kExplorer) levels = " unused (the exploring demonstrator plays the test level)";
  for (size_t r = 0; r < reps.size(); ++r) {
    std::string table;
    for (const auto& t : tables) {
      std::vector<eval::MethodResult> rows;
      for (const auto& e : t.per_seed[r]) rows.push_back(e.result);
      table += (t.title.empty() ? "" : "\n### " + t.title + "\n\n") + eval::markdown_table(rows);
    }
    core::atomic_write_text(reps[r].config.out + "/report.md",
                            std::string(header) + levels + ". Training seed " + std::to_string(reps[r].seed) +
                                " of the experiment in " + qs.out + " (its report.md has the table over seeds); "
                                "mean ± std over this seed's runs.\n\n" + table);
  }
  std::string seeds;
  for (const auto& r : reps) seeds += (seeds.empty() ? "" : ", ") + std::to_string(r.seed);
  char tail[1024];
  std::snprintf(tail, sizeof tail,
                ". Sequence layout: %s. Training seeds: %s (%zu); per seed %d evaluation runs of %d test episodes "
                "(sliding window %d). A cell is the mean over seeds of each seed's score (the mean over its "
                "runs) with a 95%% Student-t interval over seeds (no interval for one seed); the score follows "
                "the paper's rule per row (max over sliding windows of a quarter of the test episodes for the "
                "in-context methods, plain success for oracles and baselines) and plain success is beside it. "
                "Paired differences subtract two rows seed by seed (same source data, same evaluation seed). "
                "This is the project's own re-creation of the DeepMind Lab task at CPU scale, not DeepMind Lab: "
                "compare the ordering of methods with the paper's results, not the numbers. Took %.1f minutes "
                "(this run, including reused stages).\n\n",
                core::enum_name(qs.layout), seeds.c_str(), reps.size(), qs.eval.runs, qs.eval.sequencing.test_episodes,
                eval::window_width(static_cast<int>(qs.eval.sequencing.test_episodes)), minutes);
  std::string body;
  if (qs.eval.prompt_episodes > 0)
    body += "Demonstration prompt: every test run starts with " + std::to_string(qs.eval.prompt_episodes) +
            " episode(s) played by the exploring demonstrator on the run's maze (its actions executed, the "
            "policy's memory sees them; not scored), then the policy plays the scored episodes.\n\n";
  if (qs.lp_source == LpSource::kExplorer) body += explorer_markdown(qs, reps) + "\n";
  for (const auto& t : tables) {
    body += (t.title.empty() ? "" : "\n### " + t.title + "\n\n") + seed_table_markdown(t);
    if (t.title.empty()) {
      const std::string paired = paired_markdown(t);
      if (!paired.empty()) body += "\n" + paired;
      const std::string quarters = quarters_markdown(t);
      if (!quarters.empty()) body += "\n" + quarters;
    }
  }
  const std::string heldout = heldout_by_episode_markdown(reps, dirs);
  if (!heldout.empty()) body += "\n" + heldout;
  std::string charts = "\n![success](success.png)\n";
  if (!tables.empty() && tables.front().title.empty() &&
      write_incontext_chart(tables.front(),
                            qs.title + ": success along the test run (" + qs.env.task + ", re-created, CPU scale)",
                            static_cast<int>(qs.eval.sequencing.test_episodes), qs.out + "/incontext.png"))
    charts += "\n![in-context improvement](incontext.png)\n";
  core::atomic_write_text(qs.out + "/report.md", std::string(header) + levels + tail + body + charts);
  if (!tables.empty() && tables.front().title.empty()) {
    const SeedTable& t = tables.front();
    std::vector<eval::MethodResult> bars;
    for (size_t r = 0; r < t.labels.size(); ++r) {
      const auto score = eval::interval_over_seeds(column(t, r, false));
      const auto plain = eval::interval_over_seeds(column(t, r, true));
      const auto& first = t.per_seed.front()[r].result;
      bars.push_back({t.labels[r], {score.mean, score.half_width()}, first.runs, first.source,
                      {plain.mean, plain.half_width()}, first.scored_by_window});
    }
    eval::write_bar_chart(bars,
                          qs.title + " (" + qs.env.task + ", re-created, CPU scale): success %, mean and 95% CI over " +
                              std::to_string(reps.size()) + " seeds",
                          qs.out + "/success.png");
  }
  std::printf("\n%s\nreport: %s/report.md, chart: %s/success.png (%.1f min)\n", body.c_str(), qs.out.c_str(),
              qs.out.c_str(), minutes);
}

}  // namespace cec::experiment
