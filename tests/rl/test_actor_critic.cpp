// The recurrent actor-critic: unrolling through a chunk equals stepping, and episode starts
// reset the GRU state.
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include "cec/rl/actor_critic.h"

using namespace cec::rl;

namespace {
ActorCritic make_net() {
  torch::manual_seed(3);
  return ActorCritic(torch::nn::AnyModule(torch::nn::Linear(5, 8)), ActorCriticOptions(8, 4).hidden(16));
}
}  // namespace

TEST_CASE("ActorCritic unroll equals step-by-step acting, with resets", "[rl][actor_critic]") {
  auto net = make_net();
  const int64_t T = 6, N = 3;
  auto obs = torch::randn({T, N, 5});
  auto first = torch::zeros({T, N}, torch::kBool);
  first[0][1] = true;
  first[3][0] = true;
  first[4][2] = true;
  auto h0 = torch::randn({N, 16});
  auto un = net->unroll(obs, h0, first);
  auto h = h0;
  for (int64_t t = 0; t < T; ++t) {
    auto s = net->step(obs[t], h, first[t]);
    CHECK(torch::allclose(s.logits_na, un.logits_tna[t], 1e-5, 1e-6));
    CHECK(torch::allclose(s.value_n, un.values_tn[t], 1e-5, 1e-6));
    h = s.h_nh;
  }
  CHECK(torch::allclose(h, un.h_nh, 1e-5, 1e-6));
}

TEST_CASE("ActorCritic forgets the carried state at an episode start", "[rl][actor_critic]") {
  auto net = make_net();
  auto obs = torch::randn({2, 5});
  auto first = torch::tensor({true, false});
  auto a = net->step(obs, torch::randn({2, 16}), first);
  auto b = net->step(obs, torch::randn({2, 16}), first);
  auto z = net->step(obs, net->initial_state(2), torch::tensor({false, false}));
  // env 0 starts an episode: same output whatever came before, equal to a fresh state.
  CHECK(torch::allclose(a.logits_na[0], b.logits_na[0]));
  CHECK(torch::allclose(a.logits_na[0], z.logits_na[0]));
  // env 1 continues: the carried state matters.
  CHECK_FALSE(torch::allclose(a.h_nh[1], b.h_nh[1]));
}

TEST_CASE("ActorCritic gradients flow through time across the chunk", "[rl][actor_critic]") {
  auto net = make_net();
  auto obs = torch::randn({4, 1, 5}).requires_grad_(true);
  auto un = net->unroll(obs, net->initial_state(1), torch::zeros({4, 1}, torch::kBool));
  un.values_tn[3].sum().backward();
  CHECK(obs.grad()[0].abs().sum().item<double>() > 0);  // step 3's value depends on step 0
  auto obs2 = torch::randn({4, 1, 5}).requires_grad_(true);
  auto first = torch::zeros({4, 1}, torch::kBool);
  first[2][0] = true;
  auto un2 = net->unroll(obs2, net->initial_state(1), first);
  un2.values_tn[3].sum().backward();
  CHECK(obs2.grad()[0].abs().sum().item<double>() == 0);  // ... unless an episode started between
}
