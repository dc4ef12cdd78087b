// The evaluator: memory carried across episodes, batched == one-at-a-time, sequencing in the CSV.
#include <catch2/catch.hpp>

#include "cec/core/error.h"
#include "cec/eval/evaluator.h"

using namespace cec;

namespace {

// One-step episodes: the rewarded action is a function of the run's env instance (fixed across its
// episodes), unknown to the policy. The observation is a constant, so only memory can help.
class HiddenTargetEnv : public envs::Env {
 public:
  explicit HiddenTargetEnv(int target) : target_(target) {
    spec_.task = "hidden_target";
    spec_.observations = {{"x", {1}, core::DType::kFloat32}};
    spec_.action = envs::ActionSpec::discrete({"a0", "a1", "a2", "a3"});
    spec_.horizon = 1;
    obs_ = envs::make_observation(spec_);
  }
  const envs::Spec& spec() const override { return spec_; }
  const envs::Observation& reset(const envs::EpisodeConfig& c) override {
    difficulty_ = c.difficulty;
    // A seed-dependent observation lets the batching test see per-episode inputs.
    *reinterpret_cast<float*>(obs_.data(0)) = static_cast<float>(c.seed % 97);
    return obs_;
  }
  envs::StepResult step(const envs::Action& action) override {
    envs::check_action(spec_, action, "hidden_target");
    envs::StepResult r;
    r.obs = &obs_;
    r.success = action.index == target_;
    r.reward = r.success ? 1.0f : 0.0f;
    r.done = true;
    r.info.difficulty = difficulty_;
    return r;
  }
  const envs::Observation& observation() const override { return obs_; }

 private:
  envs::Spec spec_;
  envs::Observation obs_;
  int target_;
  double difficulty_ = 0;
};

// Tries actions 0, 1, 2, ... and remembers the last one that was rewarded: it infers the reward
// from the fact that a rewarded episode is not followed by a change of its guess. Its memory is
// the guess per run; `forget_each_episode` wipes it at every episode start.
class GuessingPolicy : public eval::EvalPolicy {
 public:
  explicit GuessingPolicy(bool forget) : forget_(forget) {}
  void begin(int64_t runs, int64_t) override {
    guess_.assign(runs, 0);
    steps_.assign(runs, 0);
  }
  torch::Tensor act(const std::map<std::string, torch::Tensor>&, const torch::Tensor& start_r) override {
    auto out = torch::zeros({static_cast<int64_t>(guess_.size())}, torch::kInt64);
    for (size_t i = 0; i < guess_.size(); ++i) {
      if (forget_ && start_r[i].item<bool>()) guess_[i] = 0;
      out[i] = guess_[i];
      steps_[i]++;
    }
    return out;
  }
  // The env tells the test policy nothing; the test feeds the outcome back through `observe`.
  void observe(size_t slot, bool success) {
    if (!success) guess_.at(slot) = (guess_.at(slot) + 1) % 4;
  }
  std::string name() const override { return forget_ ? "forgetful" : "guessing"; }

  std::vector<int64_t> guess_, steps_;
  bool forget_;
};

// Wraps HiddenTargetEnv so the policy learns the outcome of each episode (a memory test policy
// must see the reward somehow; CEC sees it through the next observations).
class FeedbackEnv : public HiddenTargetEnv {
 public:
  FeedbackEnv(int target, GuessingPolicy* policy, size_t slot) : HiddenTargetEnv(target), policy_(policy), slot_(slot) {}
  envs::StepResult step(const envs::Action& action) override {
    auto r = HiddenTargetEnv::step(action);
    policy_->observe(slot_, r.success);
    return r;
  }

 private:
  GuessingPolicy* policy_;
  size_t slot_;
};

eval::EvaluatorOptions options(int runs, int batch, int threads) {
  eval::EvaluatorOptions o;
  o.runs = runs;
  o.batch = batch;
  o.threads = threads;
  o.sequencing.test_episodes = 20;
  return o;
}

// A stateless policy mixing the observation and the run's step count: any mix-up of rows,
// seeds or episode order between batched and sequential evaluation changes its actions.
class HashPolicy : public eval::EvalPolicy {
 public:
  void begin(int64_t runs, int64_t) override { t_.assign(runs, 0); }
  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor&) override {
    const auto x = obs_r.at("x");
    auto out = torch::zeros({x.size(0)}, torch::kInt64);
    for (int64_t i = 0; i < x.size(0); ++i) out[i] = (static_cast<int64_t>(x[i][0].item<float>()) + t_[i]++) % 4;
    return out;
  }
  std::string name() const override { return "hash"; }
  std::vector<int64_t> t_;
};

}  // namespace

TEST_CASE("memory is carried across the episodes of a run") {
  for (bool forget : {false, true}) {
    GuessingPolicy policy(forget);
    const int runs = 4;
    auto make = [&](int run) { return std::make_unique<FeedbackEnv>(run % 4, &policy, run); };
    const auto result = eval::evaluate(make, policy, options(runs, runs, 1), 1.0);
    int late_successes = 0, late = 0;
    for (const auto& e : result.episodes)
      if (e.episode >= 4) {
        late++;
        late_successes += e.success;
      }
    if (!forget) {
      // After at most 4 tries every run has found its target and keeps it.
      REQUIRE(late_successes == late);
      REQUIRE(result.score.mean == Approx(1.0));
    } else {
      // Wiping the memory at every episode start means always guessing action 0.
      REQUIRE(late_successes == late / 4);
    }
  }
}

TEST_CASE("batched and one-at-a-time evaluation give the same results for the same seeds") {
  auto make = [](int run) { return std::make_unique<HiddenTargetEnv>((run * 7) % 4); };
  HashPolicy p1, p2, p3;
  const auto batched = eval::evaluate(make, p1, options(6, 6, 2), 1.0);
  const auto single = eval::evaluate(make, p2, options(6, 1, 1), 1.0);
  const auto partial = eval::evaluate(make, p3, options(6, 4, 1), 1.0);
  REQUIRE(batched.episodes.size() == single.episodes.size());
  for (size_t i = 0; i < batched.episodes.size(); ++i) {
    REQUIRE(batched.episodes[i].run == single.episodes[i].run);
    REQUIRE(batched.episodes[i].success == single.episodes[i].success);
    REQUIRE(partial.episodes[i].success == single.episodes[i].success);
  }
  REQUIRE(batched.run_scores == single.run_scores);
  REQUIRE(batched.score.mean > 0.0);
  // Plain success per run, recounted from the episode records: wins / test episodes.
  std::vector<int> wins(6, 0), tests(6, 0);
  for (const auto& e : batched.episodes)
    if (e.test) ++tests[e.run], wins[e.run] += e.success;
  REQUIRE(batched.run_plain.size() == 6);
  double sum = 0;
  for (int r = 0; r < 6; ++r) {
    CHECK(batched.run_plain[r] == Approx(static_cast<double>(wins[r]) / tests[r]));
    CHECK(batched.run_plain[r] <= batched.run_scores[r] + 1e-12);  // the best window is at least the mean
    sum += batched.run_plain[r];
  }
  CHECK(batched.plain.mean == Approx(sum / 6));
}

TEST_CASE("auto sequencing in the evaluator scores only test-level episodes, each run starts at the bottom") {
  GuessingPolicy policy(false);
  // 4 runs in 2 slots: runs 2 and 3 follow runs 0 and 1 in the same slot (run r in slot r % 2),
  // after those reached the test level, and must start from the lowest level again (no sequencing
  // state leaks between runs). The policy is told the outcome in the run's slot.
  auto make = [&](int run) { return std::make_unique<FeedbackEnv>(2, &policy, run % 2); };
  auto o = options(4, 2, 1);
  o.sequencing.mode = eval::SequencingMode::kAuto;
  o.sequencing.levels = {0.1, 0.5};
  o.sequencing.auto_successes = 2;
  o.sequencing.test_episodes = 8;
  const auto result = eval::evaluate(make, policy, o, 0.9);
  for (int run = 0; run < 4; ++run) {
    std::vector<double> difficulties;
    for (const auto& e : result.episodes)
      if (e.run == run) difficulties.push_back(e.difficulty);
    INFO("run " << run);
    // Guesses 0, 1 fail, 2 succeeds twice -> promoted; at 0.5 two more successes -> test level.
    const std::vector<double> expected{0.1, 0.1, 0.1, 0.1, 0.5, 0.5, 0.9, 0.9, 0.9, 0.9, 0.9, 0.9, 0.9, 0.9};
    REQUIRE(difficulties == expected);
  }
  int scored = 0;
  for (const auto& e : result.episodes) scored += e.test;
  REQUIRE(scored == 32);
  REQUIRE(result.score.mean == Approx(1.0));
}

TEST_CASE("a demonstration prompt: teacher episodes executed, shown to the policy, not scored") {
  // The teacher knows each run's target and plays it; the policy is told what was executed.
  GuessingPolicy policy(false);
  const int runs = 3;
  class Recording : public eval::EvalPolicy {
   public:
    explicit Recording(GuessingPolicy& inner) : inner_(inner) {}
    void begin(int64_t r, int64_t f) override { inner_.begin(r, f); }
    torch::Tensor act(const std::map<std::string, torch::Tensor>& o, const torch::Tensor& s) override {
      return inner_.act(o, s);
    }
    void executed(const torch::Tensor& a) override { executed_.push_back(a.clone()); }
    std::string name() const override { return "recording"; }
    std::vector<torch::Tensor> executed_;
    GuessingPolicy& inner_;
  } recording(policy);
  auto make = [&](int run) { return std::make_unique<FeedbackEnv>(run % 4 + 1, &policy, run); };
  auto o = options(runs, runs, 1);
  o.sequencing.test_episodes = 5;
  o.prompt_episodes = 2;
  int teacher_calls = 0;
  const eval::Teacher teacher = [&](int run, envs::Env&) {
    ++teacher_calls;
    return static_cast<int64_t>(run % 4 + 1);
  };
  const auto result = eval::evaluate(make, recording, o, 1.0, {}, teacher);
  CHECK(teacher_calls == runs * 2);  // one-step episodes: one call per prompt episode and run
  REQUIRE(recording.executed_.size() == 2);
  CHECK(torch::equal(recording.executed_[0], torch::tensor({1, 2, 3}, torch::kInt64)));
  CHECK(torch::equal(recording.executed_[1], torch::tensor({1, 2, 3}, torch::kInt64)));
  REQUIRE(result.episodes.size() == static_cast<size_t>(runs * 7));
  for (const auto& e : result.episodes) {
    CHECK(e.test == (e.episode >= 2));
    if (e.episode < 2) CHECK(e.success);  // the teacher's episodes succeed
  }
  // The prompt is not scored: plain success is over the 5 policy episodes only.
  for (int r = 0; r < runs; ++r) {
    int wins = 0;
    for (const auto& e : result.episodes)
      if (e.run == r && e.test) wins += e.success;
    CHECK(result.run_plain[static_cast<size_t>(r)] == Approx(wins / 5.0));
  }
  GuessingPolicy other(false);
  auto no_teacher = options(runs, runs, 1);
  no_teacher.prompt_episodes = 1;
  CHECK_THROWS_WITH(eval::evaluate(make, other, no_teacher, 1.0), Catch::Contains("prompt_episodes") &&
                                                                      Catch::Contains("teacher"));
}
