// Generalised Advantage Estimation: a backward recursion over the rollout, in float32 on the CPU.
#include "cec/rl/gae.h"

#include "cec/core/error.h"

namespace cec::rl {

GaeResult compute_gae(const torch::Tensor& rewards_tn, const torch::Tensor& values_tn,
                      const torch::Tensor& dones_tn, const torch::Tensor& last_values_n, double gamma,
                      double lambda) {
  check(rewards_tn.dim() == 2 && values_tn.sizes() == rewards_tn.sizes() &&
            dones_tn.sizes() == rewards_tn.sizes(),
        "compute_gae: rewards, values and dones must all be [T, N]");
  check(last_values_n.dim() == 1 && last_values_n.size(0) == rewards_tn.size(1),
        "compute_gae: last_values must be [N]");
  const int64_t T = rewards_tn.size(0), N = rewards_tn.size(1);
  auto r = rewards_tn.to(torch::kFloat32).contiguous();
  auto v = values_tn.to(torch::kFloat32).contiguous();
  auto d = dones_tn.to(torch::kFloat32).contiguous();
  auto lv = last_values_n.to(torch::kFloat32).contiguous();
  auto adv = torch::zeros({T, N}, torch::kFloat32);
  const float* rp = r.data_ptr<float>();
  const float* vp = v.data_ptr<float>();
  const float* dp = d.data_ptr<float>();
  const float* lp = lv.data_ptr<float>();
  float* ap = adv.data_ptr<float>();
  const float g = static_cast<float>(gamma), gl = static_cast<float>(gamma * lambda);
  for (int64_t n = 0; n < N; ++n) {
    float next_adv = 0.f, next_value = lp[n];
    for (int64_t t = T - 1; t >= 0; --t) {
      const int64_t i = t * N + n;
      const float live = 1.f - dp[i];
      const float delta = rp[i] + g * next_value * live - vp[i];
      next_adv = delta + gl * live * next_adv;
      ap[i] = next_adv;
      next_value = vp[i];
    }
  }
  return {adv, adv + v};
}

}  // namespace cec::rl
