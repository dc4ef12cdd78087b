// The CEC policy as an evaluation policy: greedy actions are the argmax of the policy's own
// distribution (a second code path), sampled actions follow a seeded generator.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include "cec/eval/cec_eval_policy.h"

using namespace cec;

namespace {
models::CecPolicyOptions tiny() {
  models::CecPolicyOptions o = models::CecPolicyOptions::maze();
  o.observations({models::ObsKeySpec{"symbolic", {4, 9, 9}, "uint8"}}).encoder("symbolic");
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
  p.begin(3);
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
