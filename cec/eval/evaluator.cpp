// The evaluator: batched runs with memory across episodes, sequencing and the sliding-window score.
#include "cec/eval/evaluator.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/progress.h"
#include "cec/core/rng.h"
#include "envs/vector_env.h"

namespace cec::eval {

void EvaluatorOptions::validate(const std::string& where) const {
  if (runs <= 0) fail_input(where, "eval.runs", "a positive count", std::to_string(runs));
  if (batch <= 0) fail_input(where, "eval.batch", "a positive count", std::to_string(batch));
  if (threads <= 0) fail_input(where, "eval.threads", "a positive count", std::to_string(threads));
  if (prompt_episodes < 0)
    fail_input(where, "eval.prompt_episodes", "an integer >= 0 (0 = no demonstration prompt)",
               std::to_string(prompt_episodes));
  if (run_begin < 0 || run_end < 0 || run_end > runs || (run_end > 0 && run_begin > run_end))
    fail_input(where, "eval runs shard", "0 <= run_begin <= run_end <= runs (" + std::to_string(runs) + ")",
               "[" + std::to_string(run_begin) + ", " + std::to_string(run_end) + ")");
  sequencing.validate(where);
}

void check_policy_actions(const torch::Tensor& actions_r, const envs::ActionSpec& spec, int64_t runs,
                          const std::string& policy) {
  std::string found = std::string(actions_r.is_floating_point() ? "floating" : "integer") + " [";
  for (int64_t d = 0; d < actions_r.dim(); ++d) found += (d ? ", " : "") + std::to_string(actions_r.size(d));
  found += "]";
  const bool ok = spec.continuous()
                      ? actions_r.dim() == 2 && actions_r.size(0) == runs && actions_r.size(1) == spec.dim &&
                            actions_r.is_floating_point()
                      : actions_r.dim() == 1 && actions_r.size(0) == runs && !actions_r.is_floating_point();
  if (!ok) {
    const std::string expected = spec.continuous()
                                     ? "floating [" + std::to_string(runs) + ", " + std::to_string(spec.dim) + "]"
                                     : "integer [" + std::to_string(runs) + "]";
    fail_input("policy " + policy, "actions", expected + " (the env takes " + spec.describe() + ")", found);
  }
}

EvalResult evaluate(const std::function<std::unique_ptr<envs::Env>(int)>& make_env, EvalPolicy& policy,
                    const EvaluatorOptions& options, double test_difficulty, const EnvObserver& observer,
                    const Teacher& teacher, const Recording& recording) {
  options.validate("evaluator options");
  const bool record = static_cast<bool>(recording.labeller);
  if (record && !recording.sink) throw Error("evaluate: a recording needs a sink");
  const int64_t prompt = options.prompt_episodes;
  if (prompt > 0 && !teacher)
    fail_input("evaluator options", "eval.prompt_episodes",
               "0 here: a demonstration prompt needs a teacher (the maze runner's explorer)", std::to_string(prompt));
  const auto t0 = std::chrono::steady_clock::now();
  EvalResult result;
  std::vector<std::vector<EpisodeRecord>> per_run(options.runs);
  const int first_run = options.run_begin, end_run = options.run_end > 0 ? options.run_end : options.runs;
  core::Progress progress("eval " + policy.name(), end_run - first_run, "runs");
  int runs_done = 0;

  for (int group_start = first_run; group_start < end_run; group_start += options.batch) {
    const int g = std::min(options.batch, end_run - group_start);
    std::vector<Sequencer> sequencers(g, Sequencer(options.sequencing, test_difficulty));
    envs::VectorEnv venv([&](int i) { return make_env(group_start + i); },
                         envs::VectorEnvOptions{g, options.threads, options.seed, group_start});
    // Before every episode of run i: score the one that ended, then ask the run's sequencer.
    venv.set_episode_hook([&](int i, int64_t, const envs::FinishedEpisode* last, envs::EpisodeConfig& c) {
      Sequencer& seq = sequencers[i];
      const int run = group_start + i;
      if (last) {
        if (observer) observer(run, last->episode, venv.env(i));  // the last state, before the reset
        EpisodeRecord rec;
        rec.run = run;
        rec.level = seq.level();
        rec.episode = static_cast<int>(last->episode);
        const bool prompted = last->episode < prompt;
        rec.difficulty = prompted ? test_difficulty : seq.difficulty();
        rec.test = !prompted && seq.at_test_level();
        rec.ret = last->ret;
        rec.success = last->success;
        rec.length = last->length;
        per_run[run].push_back(rec);
        if (!prompted) seq.record(last->success);
      }
      if (seq.finished()) return false;
      // The next episode: a prompt episode at the test level, or the sequencer's.
      const int64_t next = last ? last->episode + 1 : 0;
      c.difficulty = next < prompt ? test_difficulty : seq.difficulty();
      return true;
    });
    const envs::Spec& spec = venv.spec();
    if (record && spec.action.continuous())
      fail_input("evaluator options", "recording", "a discrete-action env (labels are action indices)",
                 spec.action.describe());
    std::vector<LabelledEpisode> playing(record ? g : 0);     // the episode each run is in
    std::vector<std::vector<LabelledEpisode>> played(playing.size());  // its finished ones
    const envs::VectorBatch& batch = venv.reset();
    auto observe_all = [&]() {
      if (!observer) return;
      const bool* active = batch.active.data_ptr<bool>();
      for (int i = 0; i < g; ++i)
        if (active[i]) observer(group_start + i, batch.episode_index[i], venv.env(i));
    };
    observe_all();
    policy.begin(g, group_start);
    int active = venv.active_count();
    while (active > 0) {
      torch::Tensor actions_r = policy.act(batch.obs, batch.first);
      check_policy_actions(actions_r, spec.action, g, policy.name());
      if (prompt > 0) {
        // The teacher plays the runs that are in a prompt episode; the policy is told.
        const bool* on = batch.active.data_ptr<bool>();
        torch::Tensor executed;  // a copy only once some run is in a prompt episode
        for (int i = 0; i < g; ++i) {
          if (!on[i] || batch.episode_index[i] >= prompt) continue;
          if (!executed.defined()) executed = actions_r.clone();
          executed[i] = teacher(group_start + i, venv.env(i));
        }
        if (executed.defined()) {
          policy.executed(executed);
          actions_r = executed;
        }
      }
      std::vector<int> stepped;  // the runs this step moves (recording only)
      if (record) {
        const bool* on = batch.active.data_ptr<bool>();
        const torch::Tensor executed = actions_r.to(torch::kInt64).contiguous();
        const int64_t* executed_r = executed.data_ptr<int64_t>();
        for (int i = 0; i < g; ++i) {
          if (!on[i]) continue;
          LabelledEpisode& e = playing[static_cast<size_t>(i)];
          for (const auto& [key, field] : batch.obs) e.obs[key].push_back(field[i].clone());
          e.labels.push_back(recording.labeller(group_start + i, venv.env(i)));
          e.executed.push_back(executed_r[i]);
          stepped.push_back(i);
        }
      }
      venv.step(actions_r);
      policy.observe(batch.raw_reward, batch.done);
      if (record) {
        const float* reward = batch.raw_reward.data_ptr<float>();
        for (const int i : stepped) playing[static_cast<size_t>(i)].rewards.push_back(reward[i]);
        for (const auto& f : batch.finished) {
          LabelledEpisode& e = playing[static_cast<size_t>(f.env)];
          check(static_cast<int64_t>(e.labels.size()) == f.length,
                "evaluate: a recorded episode's steps disagree with the env's length");
          e.run = group_start + f.env;
          e.episode = f.episode;
          e.seed = f.seed;
          e.difficulty = f.difficulty;
          e.success = f.success;
          e.ret = f.raw_return;
          played[static_cast<size_t>(f.env)].push_back(std::move(e));
          e = LabelledEpisode{};
        }
      }
      result.steps += active;
      const int now = venv.active_count();
      for (int k = 0; k < active - now; ++k) progress.update(++runs_done);
      active = now;
      observe_all();
    }
    for (auto& episodes : played)
      for (auto& e : episodes) recording.sink(std::move(e));
  }
  progress.finish();

  std::vector<EpisodeRecord> records;
  for (int r = first_run; r < end_run; ++r) records.insert(records.end(), per_run[r].begin(), per_run[r].end());
  const int64_t steps = result.steps;
  result = score_runs(std::move(records), end_run - first_run);
  result.steps = steps;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

EvalResult score_runs(std::vector<EpisodeRecord> episodes, int runs) {
  std::stable_sort(episodes.begin(), episodes.end(), [](const EpisodeRecord& a, const EpisodeRecord& b) {
    return a.run != b.run ? a.run < b.run : a.episode < b.episode;
  });
  EvalResult result;
  result.episodes = std::move(episodes);
  std::vector<double> scores;
  for (size_t i = 0; i < result.episodes.size();) {
    std::vector<bool> test_successes;
    size_t j = i;
    for (; j < result.episodes.size() && result.episodes[j].run == result.episodes[i].run; ++j)
      if (result.episodes[j].test) test_successes.push_back(result.episodes[j].success);
    i = j;
    scores.push_back(max_window_success(test_successes, window_width(static_cast<int>(test_successes.size()))));
    const auto wins = std::count(test_successes.begin(), test_successes.end(), true);
    result.run_plain.push_back(test_successes.empty() ? 0.0 : static_cast<double>(wins) / test_successes.size());
  }
  check(static_cast<int>(scores.size()) == runs,
        "score_runs: episodes of " + std::to_string(scores.size()) + " runs, expected " + std::to_string(runs));
  result.run_scores = scores;
  if (runs > 0) {
    result.score = mean_std(scores);
    result.plain = mean_std(result.run_plain);
  }
  return result;
}

std::string serialise_episodes(const EvalResult& result) {
  std::string text;
  char line[256];
  for (const auto& e : result.episodes) {
    std::snprintf(line, sizeof line, "%d %d %.17g %d %d %.17g %d %lld\n", e.run, e.level, e.difficulty, e.episode,
                  e.test ? 1 : 0, e.ret, e.success ? 1 : 0, static_cast<long long>(e.length));
    text += line;
  }
  return text;
}

std::vector<EpisodeRecord> parse_episodes(const std::string& text, const std::string& where) {
  std::vector<EpisodeRecord> out;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    EpisodeRecord e;
    int test = 0, success = 0;
    long long length = 0;
    char extra = 0;
    if (std::sscanf(line.c_str(), "%d %d %lg %d %d %lg %d %lld %c", &e.run, &e.level, &e.difficulty, &e.episode, &test,
                    &e.ret, &success, &length, &extra) != 8)
      fail_input(where, "line " + std::to_string(n), "run level difficulty episode test return success length",
                 "'" + line + "'");
    e.test = test != 0;
    e.success = success != 0;
    e.length = length;
    out.push_back(e);
  }
  return out;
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
