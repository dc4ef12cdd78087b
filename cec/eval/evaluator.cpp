// The evaluator: batched runs with memory across episodes, sequencing and the sliding-window score.
#include "cec/eval/evaluator.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/progress.h"
#include "cec/core/rng.h"
#include "cec/core/thread_pool.h"

namespace cec::eval {

void EvaluatorOptions::validate(const std::string& where) const {
  if (runs <= 0) fail_input(where, "eval.runs", "a positive count", std::to_string(runs));
  if (batch <= 0) fail_input(where, "eval.batch", "a positive count", std::to_string(batch));
  if (threads <= 0) fail_input(where, "eval.threads", "a positive count", std::to_string(threads));
  sequencing.validate(where);
}

namespace {

torch::ScalarType torch_dtype(envs::DType d) { return d == envs::DType::kUInt8 ? torch::kUInt8 : torch::kFloat32; }

struct RunState {
  int run = 0;
  std::unique_ptr<envs::Env> env;
  Sequencer sequencer;
  int episode = 0;
  double ret = 0;
  int64_t length = 0;
  bool active = true;
  bool episode_start = true;
};

void start_episode(RunState& rs, uint64_t seed) {
  envs::EpisodeConfig cfg;
  cfg.seed = core::mix_seed(core::mix_seed(seed, rs.run), rs.episode);
  cfg.difficulty = rs.sequencer.difficulty();
  rs.env->reset(cfg);
  rs.ret = 0;
  rs.length = 0;
  rs.episode_start = true;
}

}  // namespace

EvalResult evaluate(const std::function<std::unique_ptr<envs::Env>(int)>& make_env, EvalPolicy& policy,
                    const EvaluatorOptions& options, double test_difficulty) {
  options.validate("evaluator options");
  const auto t0 = std::chrono::steady_clock::now();
  EvalResult result;
  std::vector<std::vector<EpisodeRecord>> per_run(options.runs);
  core::ThreadPool pool(options.threads);
  core::Progress progress("eval " + policy.name(), options.runs, "runs");
  int runs_done = 0;

  for (int group_start = 0; group_start < options.runs; group_start += options.batch) {
    const int g = std::min(options.batch, options.runs - group_start);
    std::vector<RunState> runs;
    runs.reserve(g);
    for (int i = 0; i < g; ++i) {
      RunState rs{group_start + i, make_env(group_start + i), Sequencer(options.sequencing, test_difficulty)};
      start_episode(rs, options.seed);
      runs.push_back(std::move(rs));
    }
    const envs::Spec& spec = runs.front().env->spec();
    std::vector<torch::Tensor> obs_buffers;
    std::map<std::string, torch::Tensor> obs_r;
    for (const auto& f : spec.observations) {
      std::vector<int64_t> shape{g};
      shape.insert(shape.end(), f.shape.begin(), f.shape.end());
      obs_buffers.push_back(torch::zeros(shape, torch::TensorOptions().dtype(torch_dtype(f.dtype))));
      obs_r[f.name] = obs_buffers.back();
    }
    policy.begin(g);
    int active = g;
    while (active > 0) {
      auto start_r = torch::zeros({g}, torch::kBool);
      auto* start = start_r.data_ptr<bool>();
      for (int i = 0; i < g; ++i) {
        const envs::Observation& o = runs[i].env->observation();
        for (size_t f = 0; f < spec.observations.size(); ++f) {
          const size_t bytes = spec.observations[f].bytes();
          std::memcpy(static_cast<uint8_t*>(obs_buffers[f].data_ptr()) + i * bytes, o.data(f), bytes);
        }
        start[i] = runs[i].episode_start;
      }
      const torch::Tensor actions_r = policy.act(obs_r, start_r).to(torch::kInt64).contiguous();
      check(actions_r.numel() == g, "policy " + policy.name() + " returned " + std::to_string(actions_r.numel()) +
                                        " actions for " + std::to_string(g) + " runs");
      const int64_t* actions = actions_r.data_ptr<int64_t>();
      std::vector<envs::StepResult> steps(g);
      pool.parallel_for(g, [&](int64_t i) {
        if (runs[i].active) steps[i] = runs[i].env->step(actions[i]);
      });
      for (int i = 0; i < g; ++i) {
        RunState& rs = runs[i];
        if (!rs.active) continue;
        ++result.steps;
        rs.episode_start = false;
        rs.ret += steps[i].reward;
        ++rs.length;
        if (!steps[i].done) continue;
        EpisodeRecord rec;
        rec.run = rs.run;
        rec.level = rs.sequencer.level();
        rec.difficulty = rs.sequencer.difficulty();
        rec.episode = rs.episode;
        rec.test = rs.sequencer.at_test_level();
        rec.ret = rs.ret;
        rec.success = steps[i].success;
        rec.length = rs.length;
        per_run[rs.run].push_back(rec);
        rs.sequencer.record(steps[i].success);
        ++rs.episode;
        if (rs.sequencer.finished()) {
          rs.active = false;
          --active;
          progress.update(++runs_done);
        } else {
          start_episode(rs, options.seed);
        }
      }
    }
  }
  progress.finish();

  std::vector<double> scores;
  for (const auto& episodes : per_run) {
    std::vector<bool> test_successes;
    for (const auto& e : episodes) {
      result.episodes.push_back(e);
      if (e.test) test_successes.push_back(e.success);
    }
    scores.push_back(max_window_success(test_successes, window_width(static_cast<int>(test_successes.size()))));
    const auto wins = std::count(test_successes.begin(), test_successes.end(), true);
    result.run_plain.push_back(test_successes.empty() ? 0.0 : static_cast<double>(wins) / test_successes.size());
  }
  result.run_scores = scores;
  result.score = mean_std(scores);
  result.plain = mean_std(result.run_plain);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

void write_episode_csv(const EvalResult& result, const std::string& path) {
  std::string text = "run,level,difficulty,episode,test,return,success,length\n";
  char line[256];
  for (const auto& e : result.episodes) {
    std::snprintf(line, sizeof line, "%d,%d,%g,%d,%d,%g,%d,%lld\n", e.run, e.level, e.difficulty, e.episode,
                  e.test ? 1 : 0, e.ret, e.success ? 1 : 0, static_cast<long long>(e.length));
    text += line;
  }
  core::atomic_write_text(path, text);
}

}  // namespace cec::eval
