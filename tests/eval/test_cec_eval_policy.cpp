// The CEC policy as an evaluation policy: greedy actions are the argmax of the policy's own
// distribution (a second code path), sampled actions follow a seeded generator.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include "cec/eval/cec_eval_policy.h"
#include "cec/eval/evaluator.h"
#include "envs/manip/manip_task_env.h"

using namespace cec;

namespace {
models::CecPolicyOptions tiny() {
  models::CecPolicyOptions o = models::CecPolicyOptions::maze();
  o.observations({cec::core::ObsSpec{"symbolic", {4, 9, 9}, cec::core::DType::kUInt8}}).encoder(cec::models::EncoderKind::kSymbolic);
  o.symbolic().channels({4}).out_dim(16);
  o.txl().hidden(16).layers(1).heads(2).context_len(8).memory_size(16);
  o.categorical().hidden(16);
  return o;
}

std::map<std::string, torch::Tensor> obs_at(int t) {
  torch::manual_seed(100 + t);
  return {{"symbolic", torch::randint(0, 3, {3, 4, 9, 9}, torch::kUInt8)}};
}

// Actions of 12 steps of 3 runs, one episode start at step 0.
std::vector<torch::Tensor> play(eval::EvalPolicy& p) {
  p.begin(3, 0);
  std::vector<torch::Tensor> out;
  for (int t = 0; t < 12; ++t) out.push_back(p.act(obs_at(t), torch::full({3}, t == 0, torch::kBool)).clone());
  return out;
}
}  // namespace

TEST_CASE("greedy evaluation takes the argmax of the policy's distribution, sampling follows its seed") {
  torch::manual_seed(1);
  models::CecPolicy policy(tiny());
  torch::manual_seed(1);
  models::CecPolicy twin(tiny());  // same weights, stepped by hand
  twin->eval();
  eval::CecEvalPolicy greedy(policy, false, "greedy");
  const auto g = play(greedy);
  auto state = twin->initial_state(3);
  auto prev = torch::full({3}, -1, torch::kInt64);
  for (int t = 0; t < 12; ++t) {
    const auto params = twin->step(obs_at(t), prev, torch::full({3}, t == 0, torch::kBool), state);
    prev = params.logits_na.argmax(-1);
    CHECK(torch::equal(g[t], prev));
  }
  eval::CecEvalPolicy s1(policy, false, "s1", /*greedy=*/false, 7), s1b(policy, false, "s1b", false, 7),
      s2(policy, false, "s2", false, 8);
  const auto a = play(s1), b = play(s1b), c = play(s2);
  int same_seed_equal = 0, other_seed_equal = 0, equal_to_greedy = 0;
  for (int t = 0; t < 12; ++t) {
    same_seed_equal += torch::equal(a[t], b[t]);
    other_seed_equal += torch::equal(a[t], c[t]);
    equal_to_greedy += torch::equal(a[t], g[t]);
    CHECK(a[t].min().item<int64_t>() >= 0);
    CHECK(a[t].max().item<int64_t>() < 7);
  }
  CHECK(same_seed_equal == 12);
  // An untrained head is near uniform over 7 actions: 3 sampled actions rarely all match.
  CHECK(other_seed_equal < 6);
  CHECK(equal_to_greedy < 6);
}

TEST_CASE("executed actions (a demonstration prompt) become the previous-action input") {
  torch::manual_seed(2);
  models::CecPolicy policy(tiny());
  torch::manual_seed(2);
  models::CecPolicy twin(tiny());
  twin->eval();
  eval::CecEvalPolicy p(policy, false, "p");
  p.begin(3, 0);
  auto state = twin->initial_state(3);
  auto prev = torch::full({3}, -1, torch::kInt64);
  for (int t = 0; t < 10; ++t) {
    const auto start = torch::full({3}, t == 0, torch::kBool);
    const auto a = p.act(obs_at(t), start).clone();
    const auto params = twin->step(obs_at(t), prev, start, state);
    CHECK(torch::equal(a, params.logits_na.argmax(-1)));
    prev = params.logits_na.argmax(-1);
    if (t % 3 == 1) {
      // A teacher's actions executed instead: both the policy and the hand-stepped twin see them.
      const auto teacher = (prev + 1 + t).remainder(7);
      p.executed(teacher);
      prev = teacher;
    }
  }
}

namespace {

// Records each run's actions by global run index, whatever the batching.
class Recorder : public eval::EvalPolicy {
 public:
  explicit Recorder(eval::EvalPolicy& inner) : inner_(inner) {}
  void begin(int64_t runs, int64_t first_run) override {
    first_ = first_run;
    runs_ = runs;
    inner_.begin(runs, first_run);
  }
  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& start_r) override {
    const auto a = inner_.act(obs_r, start_r);
    for (int64_t r = 0; r < runs_; ++r) actions[first_ + r].push_back(a[r].clone());
    return a;
  }
  std::string name() const override { return inner_.name(); }
  std::map<int64_t, std::vector<torch::Tensor>> actions;

 private:
  eval::EvalPolicy& inner_;
  int64_t first_ = 0, runs_ = 0;
};

models::CecPolicyOptions tiny_gmm() {
  models::CecPolicyOptions o = models::CecPolicyOptions::manip();
  o.observations({{"robot0_eef_pos", {3}, cec::core::DType::kFloat32}, {"object", {10}, cec::core::DType::kFloat32}});
  o.txl().hidden(16).layers(1).heads(2).context_len(8).memory_size(16);
  o.gmm().hidden(16).modes(3).mean_last_layer_gain(1.0);
  return o;
}

std::map<int64_t, std::vector<torch::Tensor>> play_lift(models::CecPolicy policy, bool reset_each_episode,
                                                        uint64_t seed, int batch) {
  eval::CecEvalPolicy p(policy, reset_each_episode, "gmm", /*greedy=*/true, seed);
  Recorder rec(p);
  envs::manip::ManipEnvOptions lift;
  lift.horizon = 3;
  eval::EvaluatorOptions o;
  o.runs = 3;
  o.batch = batch;
  o.sequencing.test_episodes = 2;
  eval::evaluate([&](int) { return std::make_unique<envs::manip::ManipTaskEnv>(lift); }, rec, o, 0.0);
  return rec.actions;
}

bool same(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b, size_t from, size_t to) {
  for (size_t t = from; t < to; ++t)
    if (!torch::equal(a[t], b[t])) return false;
  return true;
}

}  // namespace

TEST_CASE("GMM policy on Lift: low-noise actions reproducible per seed and run, memory across episodes", "[manip]") {
  torch::manual_seed(3);
  models::CecPolicy policy(tiny_gmm());
  const auto a = play_lift(policy, false, 5, 3);
  const auto b = play_lift(policy, false, 5, 1);  // one run at a time: same per-run generators
  const auto c = play_lift(policy, false, 6, 3);
  const auto wiped = play_lift(policy, true, 5, 3);
  REQUIRE(a.size() == 3);
  for (int64_t r = 0; r < 3; ++r) {
    REQUIRE(a.at(r).size() == 6);  // 2 episodes of 3 steps
    CHECK(a.at(r)[0].sizes() == torch::IntArrayRef({7}));
    CHECK(a.at(r)[0].dtype() == torch::kFloat32);
    CHECK(a.at(r)[0].abs().max().item<float>() <= 1.0f + 1e-3f);  // tanh means + 1e-4 noise
    CHECK(same(a.at(r), b.at(r), 0, 6));
    CHECK_FALSE(same(a.at(r), c.at(r), 0, 6));
    // The first episode is played from the same empty memory either way; in the second, CEC still
    // attends to the first episode while the wiped policy starts afresh.
    CHECK(same(a.at(r), wiped.at(r), 0, 3));
    CHECK_FALSE(same(a.at(r), wiped.at(r), 3, 6));
  }
  CHECK_FALSE(same(a.at(0), a.at(1), 0, 6));  // runs draw from their own generators
}
