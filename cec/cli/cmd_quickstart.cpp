// `cec quickstart`: the README's main job. A small end-to-end CEC experiment on the goal maze at
// CPU scale (symbolic view): PPO source agents record learning-progress and task-difficulty data,
// CEC and two same-architecture baselines train on it, and everything (with the RL oracles) is
// evaluated with memory across episodes. Prints the table; writes report.md and a bar chart.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <atomic>
#include <future>

#include "cec/cli/command.h"
#include "cec/cli/policy_loading.h"
#include "cec/config/yaml_bind.h"
#include "cec/core/fs.h"
#include "cec/core/progress.h"
#include "cec/core/runtime.h"
#include "cec/eval/eval_run.h"
#include "cec/rl/ppo_learner.h"
#include "cec/train/checkpoint.h"
#include "cec/train/train_run.h"
#include "curricula/curriculum_resolver.h"

namespace {

using namespace cec;

// Every number of the experiment, with the CPU-scale defaults that finish in about 20 minutes on
// 2 cores (docs/quickstart.md explains each choice and how it scales down the paper's protocol).
struct QuickstartConfig {
  std::string out = "runs/quickstart";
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

  QuickstartConfig() {
    env.task = "goal_maze";
    env.observation = "symbolic";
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
    policy.encoder("symbolic");
    policy.observations({models::ObsKeySpec{"symbolic", {4, 9, 9}, "uint8"}});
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
    eval.sequencing.test_episodes = 20;
  }

  template <class V>
  void fields(V& v) {
    v("out", out);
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
  }
};

const char* kHelp =
    "cec quickstart [CONFIG] [key.sub=value ...]\n"
    "\n"
    "Runs the whole pipeline on the goal maze at CPU scale (docs/quickstart.md), with the embedded\n"
    "defaults unless CONFIG or overrides change them:\n"
    "  1. PPO at the test level (learning-progress data, RL oracle) and curriculum PPO over the\n"
    "     train levels up to the test level (task-difficulty data, curriculum RL oracle);\n"
    "  2. CEC on the learning-progress and task-difficulty curricula, each also without\n"
    "     cross-episodic attention, and \"BC w/ expert data\" (two runs side by side);\n"
    "  3. evaluation of all seven with memory across episodes (20 runs);\n"
    "  4. the markdown table on stdout, <out>/report.md and <out>/success.png.\n"
    "Every stage resumes: a second run reuses the collected data and trained checkpoints.\n"
    "Results are on the project's re-created maze, not DeepMind Lab.";

void run_ppo(const rl::PpoOptions& options, const std::string& dir) {
  if (core::file_exists(dir + "/policy_final.pt")) {
    spdlog::info("quickstart: reusing {}", dir);
    return;
  }
  spdlog::info("quickstart: collecting PPO data into {}", dir);
  core::ensure_dir(dir);
  core::atomic_write_text(dir + "/config.yaml", config::dump(config::to_yaml(options)));
  rl::PpoLearner learner(options, dir, "quickstart");
  const auto plan = rl::plan_levels(options, "quickstart");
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

curricula::LevelSpec level(const std::string& name, const std::string& source, double difficulty) {
  curricula::LevelSpec l;
  l.name = name;
  l.sources = {source};
  l.difficulties = {difficulty};
  l.order = "stage";
  return l;
}

std::string run_cec(const QuickstartConfig& qs, const std::string& name, const curricula::CurriculumSpec& curriculum,
                    int64_t c_max, bool cross_episodic) {
  train::TrainConfig tc;
  tc.name = name;
  tc.runs_dir = qs.out;
  tc.policy = qs.policy;
  tc.data.curriculum = curriculum;
  tc.data.loader = qs.loader;
  tc.data.loader.c_max = c_max;
  tc.data.loader.obs_keys = {"symbolic"};
  tc.train = qs.train;
  tc.train.cross_episodic = cross_episodic;
  const std::string dir = tc.run_dir();
  const auto done = train::list_checkpoints(dir + "/checkpoints");
  if (!done.empty() && done.back().first >= tc.train.steps_to_train()) {
    spdlog::info("quickstart: reusing {}", dir);
    return dir;
  }
  spdlog::info("quickstart: training {}", dir);
  train::run_training(tc, /*resume=*/true, config::dump(config::to_yaml(tc)), "quickstart " + name);
  return dir;
}

int run_quickstart(const std::vector<std::string>& argv) {
  const auto t0 = std::chrono::steady_clock::now();
  auto stage_done = [&, last = t0](const char* stage) mutable {
    const auto now = std::chrono::steady_clock::now();
    spdlog::info("quickstart: {} done in {:.1f} min ({:.1f} min in all)", stage,
                 std::chrono::duration<double>(now - last).count() / 60.0,
                 std::chrono::duration<double>(now - t0).count() / 60.0);
    last = now;
  };
  const core::Args args(argv);
  args.allow_only({});
  const std::string file = args.positionals().empty() ? "" : args.positionals()[0];
  QuickstartConfig qs;
  config::from_yaml(config::load_with_overrides(file, args.overrides()), qs, "", file.empty() ? "quickstart" : file);
  core::ensure_dir(qs.out);
  core::atomic_write_text(qs.out + "/config.yaml", config::dump(config::to_yaml(qs)));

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
  // The two source agents are small networks: one LibTorch thread each, side by side on the two
  // cores, is faster than both threads for one agent after the other.
  {
    const int threads = core::compute_threads();
    core::set_compute_threads(1);
    auto td_run = std::async(std::launch::async, [&] { run_ppo(td, qs.out + "/ppo_td"); });
    std::exception_ptr lp_error;
    try {
      run_ppo(lp, qs.out + "/ppo_lp");
    } catch (...) {
      lp_error = std::current_exception();
    }
    td_run.wait();
    core::set_compute_threads(threads);
    if (lp_error) std::rethrow_exception(lp_error);
    td_run.get();  // rethrows the curriculum agent's error, if any
  }
  stage_done("1. source agents");

  // 2. CEC and the baselines.
  curricula::CurriculumSpec lp_curriculum;
  lp_curriculum.name = "quickstart learning progress";
  lp_curriculum.data_dir = qs.out;
  auto lp_level = level("learning progress", "ppo_lp/episodes", qs.test_difficulty);
  lp_level.pick = "even";
  lp_level.count = qs.lp_episodes;
  lp_level.split = qs.lp_levels;
  lp_curriculum.levels = {lp_level};

  curricula::CurriculumSpec td_curriculum;
  td_curriculum.name = "quickstart task difficulty";
  td_curriculum.data_dir = qs.out;
  for (double d : qs.train_levels) {
    auto l = level("difficulty " + std::to_string(d), "ppo_td/episodes", d);
    l.pick = "last";
    l.count = qs.td_episodes_per_level;
    td_curriculum.levels.push_back(l);
  }

  // BC's expert: whichever oracle's last episodes at the test level succeed more often.
  curricula::CurriculumSpec bc_curriculum;
  bc_curriculum.name = "quickstart expert data";
  bc_curriculum.data_dir = qs.out;
  std::string expert_store;
  double expert_success = -1;
  for (const char* store : {"ppo_lp/episodes", "ppo_td/episodes"}) {
    auto l = level("expert", store, qs.test_difficulty);
    l.pick = "last";
    l.count = qs.bc_episodes;
    curricula::CurriculumSpec probe = bc_curriculum;
    probe.levels = {l};
    const auto resolved = curricula::resolve_curriculum(probe, "quickstart");
    double wins = 0;
    for (const auto& e : resolved.levels[0].episodes) wins += e.success;
    const double rate = wins / std::max<size_t>(1, resolved.levels[0].episodes.size());
    spdlog::info("quickstart: {} last {} episodes at the test level: success {:.3f}", store, qs.bc_episodes, rate);
    if (rate > expert_success) {
      expert_success = rate;
      expert_store = store;
      bc_curriculum.levels = {l};
    }
  }
  spdlog::info("quickstart: BC w/ expert data trains on {}", expert_store);

  // Side by side, one LibTorch thread each (small models: faster than one after the other).
  struct Job {
    std::string name;
    const curricula::CurriculumSpec* curriculum;
    int64_t c_max;
    bool cross_episodic;
  };
  const std::vector<Job> jobs{{"cec_lp", &lp_curriculum, 1, true},
                              {"cec_td", &td_curriculum, qs.td_c_max, true},
                              {"cec_lp_no_cross_episodic", &lp_curriculum, 1, false},
                              {"cec_td_no_cross_episodic", &td_curriculum, qs.td_c_max, false},
                              {"bc_expert", &bc_curriculum, qs.td_c_max, false}};
  std::vector<std::string> dirs(jobs.size());
  {
    const int threads = core::compute_threads();
    core::set_compute_threads(std::max(1, threads / std::max(1, qs.imitation_parallel)));
    std::atomic<size_t> next{0};
    auto worker = [&] {
      for (size_t i; (i = next++) < jobs.size();) {
        try {
          dirs[i] = run_cec(qs, jobs[i].name, *jobs[i].curriculum, jobs[i].c_max, jobs[i].cross_episodic);
        } catch (...) {
          next = jobs.size();  // the other worker starts no new run
          throw;
        }
      }
    };
    std::vector<std::future<void>> workers;
    for (int w = 0; w < std::max(1, qs.imitation_parallel); ++w) workers.push_back(std::async(std::launch::async, worker));
    std::exception_ptr error;
    for (auto& w : workers) {
      try {
        w.get();
      } catch (...) {
        if (!error) error = std::current_exception();
      }
    }
    core::set_compute_threads(threads);
    if (error) std::rethrow_exception(error);
  }
  const std::string &cec_lp = dirs[0], &cec_td = dirs[1], &no_xattn = dirs[2], &td_no_xattn = dirs[3], &bc = dirs[4];
  stage_done("2. imitation training");

  // 3. Evaluation.
  struct Method {
    std::string label, kind, path;
    bool reset_each_episode;
    std::string sequencing;
  };
  const std::vector<Method> methods{
      {"Ours (TD, fixed)", "cec", cec_td, false, "fixed"},
      {"Ours (LP)", "cec", cec_lp, false, "none"},
      {"Ours (TD) w/o cross-episodic attention", "cec", td_no_xattn, true, "fixed"},
      {"Ours (LP) w/o cross-episodic attention", "cec", no_xattn, true, "none"},
      {"BC w/ expert data", "cec", bc, true, "none"},
      {"RL oracle", "ppo", qs.out + "/ppo_lp", false, "none"},
      {"Curriculum RL oracle", "ppo", qs.out + "/ppo_td", false, "none"},
  };
  std::vector<eval::MethodResult> rows;
  for (const auto& m : methods) {
    eval::EvalConfig ec;
    ec.name = "eval_" + std::filesystem::path(m.path).filename().string();
    ec.runs_dir = qs.out;
    ec.policy = m.kind;
    ec.reset_each_episode = m.reset_each_episode;
    ec.label = m.label;
    ec.env = qs.env;
    ec.env.difficulty = qs.test_difficulty;
    ec.eval = qs.eval;
    ec.eval.sequencing.mode = m.sequencing;
    ec.eval.sequencing.levels = m.sequencing == "none" ? std::vector<double>{} : qs.train_levels;
    ec.eval.sequencing.test_difficulty = qs.test_difficulty;
    std::string resolved;
    auto policy = cli::load_eval_policy(m.kind, m.path, m.reset_each_episode, m.label, &resolved, ec.greedy, ec.eval.seed);
    const std::string out_dir = qs.out + "/" + ec.name;
    auto row = eval::run_evaluation(ec, *policy, m.path, out_dir);
    spdlog::info("quickstart: {}: {:.1f} +- {:.1f}", m.label, 100 * row.score.mean, 100 * row.score.std);
    rows.push_back(row);
  }

  stage_done("3. evaluation");

  // 4. Report.
  const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 60.0;
  const std::string table = eval::markdown_table(rows);
  char header[512];
  std::snprintf(header, sizeof header,
                "# Quickstart: CEC on the re-created goal maze (CPU scale)\n\n"
                "Task: %s, %s view, test level %g rooms, train levels",
                qs.env.task.c_str(), qs.env.observation.c_str(), qs.test_difficulty);
  std::string report = header;
  for (double d : qs.train_levels) report += " " + std::to_string(static_cast<int>(d));
  char tail[512];
  std::snprintf(tail, sizeof tail,
                ". Success rate %% over %d runs of %d test episodes (max over sliding windows of a quarter of "
                "the episodes; mean ± std over runs). This is the project's own re-creation of the DeepMind Lab "
                "task at CPU scale, not DeepMind Lab: compare the ordering of methods with the paper's Goal Maze "
                "results (Table 1), not the numbers. Took %.1f minutes (this run, including reused stages).\n\n",
                qs.eval.runs, qs.eval.sequencing.test_episodes, minutes);
  report += tail + table + "\n![success](success.png)\n";
  core::atomic_write_text(qs.out + "/report.md", report);
  eval::write_bar_chart(rows, "Goal maze (re-created, CPU scale): success %", qs.out + "/success.png");
  std::printf("\n%s\nreport: %s/report.md, chart: %s/success.png (%.1f min)\n", table.c_str(), qs.out.c_str(),
              qs.out.c_str(), minutes);
  return 0;
}

}  // namespace

CEC_COMMAND("quickstart", "the main job: a small end-to-end CEC experiment on the goal maze (CPU scale)", kHelp,
            run_quickstart);
