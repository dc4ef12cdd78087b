// Rollout storage: chunks gathered for minibatches hold the right steps and carried state.
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include "cec/rl/rollout_storage.h"

using cec::rl::RolloutStorage;

TEST_CASE("RolloutStorage gathers whole chunks with their starting state", "[rl][rollout]") {
  const int64_t T = 6, N = 2, H = 3, L = 3;
  RolloutStorage st(T, N, {2}, torch::kFloat32, H, L);
  for (int64_t t = 0; t < T; ++t) {
    auto obs = torch::tensor({float(t * 10 + 0), float(t * 10 + 1), float(t * 10 + 100), float(t * 10 + 101)}).view({N, 2});
    auto h = torch::full({N, H}, float(t)) + torch::tensor({0.f, 0.5f}).unsqueeze(1);
    st.insert(t, obs, torch::tensor({t == 2, false}), h, torch::tensor({t, t + 100}),
              torch::full({N}, -float(t)), torch::full({N}, 0.f), torch::full({N}, float(t)),
              torch::tensor({t == 2 ? 1.f : 0.f, 0.f}));
  }
  st.compute_returns(torch::zeros({N}), 1.0, 1.0);
  // chunk id 3 = chunk k=1 (steps 3..5) of env n=1; chunk id 0 = steps 0..2 of env 0.
  auto b = st.gather({3, 0});
  REQUIRE(b.obs_tn.sizes() == torch::IntArrayRef({L, 2, 2}));
  for (int64_t l = 0; l < L; ++l) {
    CHECK(b.actions_tn[l][0].item<int64_t>() == 3 + l + 100);
    CHECK(b.actions_tn[l][1].item<int64_t>() == l);
    CHECK(b.obs_tn[l][0][0].item<float>() == float((3 + l) * 10 + 100));
    CHECK(b.old_logp_tn[l][1].item<float>() == -float(l));
  }
  CHECK(b.first_tn[2][1].item<bool>());
  CHECK(torch::allclose(b.h0_nh[0], torch::full({H}, 3.5f)));
  CHECK(torch::allclose(b.h0_nh[1], torch::full({H}, 0.0f)));
  // env 0's episode ends after step 2 (rewards 0+1+2 = 3 for step 0 with gamma = lambda = 1).
  CHECK(st.returns_tn()[0][0].item<float>() == Approx(3.0));
  CHECK(st.returns_tn()[3][0].item<float>() == Approx(3 + 4 + 5));
}
