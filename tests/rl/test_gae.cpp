// GAE against a hand-computed rollout with an episode boundary inside it.
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include "cec/rl/gae.h"

using cec::rl::compute_gae;

TEST_CASE("GAE matches a hand-computed example with dones", "[rl][gae]") {
  // Two envs, three steps, gamma 0.9, lambda 0.8 (gamma*lambda = 0.72).
  // env 0: r = [1, 0, 2], V = [0.5, 0.4, 0.3], done after step 1, bootstrap V = 0.6
  //   A2 = 2 + 0.9*0.6 - 0.3 = 2.24; A1 = 0 - 0.4 = -0.4 (done: no bootstrap, no carry);
  //   A0 = (1 + 0.9*0.4 - 0.5) + 0.72*(-0.4) = 0.572
  // env 1: r = 0, V = 1, done after step 2, bootstrap V = 5 (ignored: the episode ended)
  //   A2 = -1; A1 = (0.9 - 1) + 0.72*(-1) = -0.82; A0 = -0.1 + 0.72*(-0.82) = -0.6904
  auto r = torch::tensor({1.f, 0.f, 0.f, 0.f, 2.f, 0.f}).view({3, 2});
  auto v = torch::tensor({0.5f, 1.f, 0.4f, 1.f, 0.3f, 1.f}).view({3, 2});
  auto d = torch::tensor({0.f, 0.f, 1.f, 0.f, 0.f, 1.f}).view({3, 2});
  auto last = torch::tensor({0.6f, 5.f});
  auto g = compute_gae(r, v, d, last, 0.9, 0.8);
  const double expect_adv[3][2] = {{0.572, -0.6904}, {-0.4, -0.82}, {2.24, -1.0}};
  const double values[3][2] = {{0.5, 1}, {0.4, 1}, {0.3, 1}};
  for (int t = 0; t < 3; ++t)
    for (int n = 0; n < 2; ++n) {
      CHECK(g.advantages_tn[t][n].item<double>() == Approx(expect_adv[t][n]).margin(1e-5));
      CHECK(g.returns_tn[t][n].item<double>() == Approx(expect_adv[t][n] + values[t][n]).margin(1e-5));
    }
}

TEST_CASE("GAE with lambda 1 gives discounted Monte-Carlo returns", "[rl][gae]") {
  // With lambda = 1 the return target is the discounted sum of rewards to the episode end (or to
  // the bootstrap), whatever the values are.
  const int T = 6;
  const float rw[T] = {0.5f, -1.f, 2.f, 0.f, 3.f, 1.f};
  const float dn[T] = {0, 0, 1, 0, 0, 0};
  auto r = torch::from_blob(const_cast<float*>(rw), {T, 1}).clone();
  auto d = torch::from_blob(const_cast<float*>(dn), {T, 1}).clone();
  auto v = torch::rand({T, 1});
  const float boot = 4.f, gamma = 0.95f;
  auto g = compute_gae(r, v, d, torch::tensor({boot}), gamma, 1.0);
  double ret = boot;
  for (int t = T - 1; t >= 0; --t) {
    ret = rw[t] + gamma * ret * (1.0 - dn[t]);
    CHECK(g.returns_tn[t][0].item<double>() == Approx(ret).margin(1e-5));
  }
}
