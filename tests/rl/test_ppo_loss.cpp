// The PPO loss against a plain-arithmetic computation on a fixed batch.
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cec/rl/ppo_loss.h"

namespace {

struct Reference {
  double policy = 0, value = 0, entropy = 0, clip_fraction = 0;
};

// Written with scalars only, independently of the tensor code.
Reference reference_loss(const std::vector<double>& new_lp, const std::vector<double>& old_lp,
                         const std::vector<double>& adv, const std::vector<double>& new_v,
                         const std::vector<double>& old_v, const std::vector<double>& ret,
                         const std::vector<double>& ent, double clip, double vclip) {
  Reference out;
  const size_t M = new_lp.size();
  for (size_t i = 0; i < M; ++i) {
    const double ratio = std::exp(new_lp[i] - old_lp[i]);
    double clipped = ratio;
    if (clipped < 1 - clip) clipped = 1 - clip;
    if (clipped > 1 + clip) clipped = 1 + clip;
    out.policy += -std::min(ratio * adv[i], clipped * adv[i]) / M;
    double dv = new_v[i] - old_v[i];
    if (vclip > 0) {
      if (dv > vclip) dv = vclip;
      if (dv < -vclip) dv = -vclip;
      const double a = (new_v[i] - ret[i]) * (new_v[i] - ret[i]);
      const double b = (old_v[i] + dv - ret[i]) * (old_v[i] + dv - ret[i]);
      out.value += 0.5 * std::max(a, b) / M;
    } else {
      out.value += 0.5 * (new_v[i] - ret[i]) * (new_v[i] - ret[i]) / M;
    }
    out.entropy += ent[i] / M;
    if (std::abs(ratio - 1) > clip) out.clip_fraction += 1.0 / M;
  }
  return out;
}

torch::Tensor T(const std::vector<double>& x) { return torch::tensor(x, torch::kFloat64); }

}  // namespace

TEST_CASE("PPO loss equals an independent scalar computation", "[rl][ppo_loss]") {
  // Ratios exp(new - old) = e^0.5 (clipped up, A>0), e^-0.5 (clipped down, A<0: the clipped term
  // is the min), e^0.1 (inside), e^-0.4 (clipped down, A>0: the unclipped term is the min).
  const std::vector<double> new_lp{-0.5, -2.0, -1.1, -1.4};
  const std::vector<double> old_lp{-1.0, -1.5, -1.2, -1.0};
  const std::vector<double> adv{1.5, -0.7, 0.3, 2.0};
  const std::vector<double> new_v{1.0, 0.2, -0.5, 3.0};
  const std::vector<double> old_v{0.5, 0.25, -0.1, 2.0};
  const std::vector<double> ret{2.0, 0.0, 0.4, 2.5};
  const std::vector<double> ent{1.2, 0.9, 1.0, 0.5};
  for (double vclip : {0.2, 0.0}) {
    cec::rl::PpoLossOptions opt;
    opt.clip = 0.2;
    opt.value_clip = vclip;
    opt.value_coef = 0.5;
    opt.entropy_coef = 0.01;
    auto nl = T(new_lp).requires_grad_(true);
    auto nv = T(new_v).requires_grad_(true);
    auto got = cec::rl::ppo_loss(nl, T(old_lp), T(adv), nv, T(old_v), T(ret), T(ent), opt);
    const auto ref = reference_loss(new_lp, old_lp, adv, new_v, old_v, ret, ent, 0.2, vclip);
    CHECK(got.policy.item<double>() == Approx(ref.policy).epsilon(1e-10));
    CHECK(got.value.item<double>() == Approx(ref.value).epsilon(1e-10));
    CHECK(got.entropy.item<double>() == Approx(ref.entropy).epsilon(1e-10));
    CHECK(got.total.item<double>() == Approx(ref.policy + 0.5 * ref.value - 0.01 * ref.entropy).epsilon(1e-10));
    CHECK(got.clip_fraction == Approx(ref.clip_fraction));
    // The clipped steps carry no policy gradient: d loss / d new_logp = -ratio*A/M only where the
    // unclipped term is the active minimum (steps 2 and 3), zero elsewhere.
    got.total.backward();
    auto g = nl.grad();
    CHECK(g[0].item<double>() == Approx(0.0).margin(1e-12));
    CHECK(g[1].item<double>() == Approx(0.0).margin(1e-12));
    CHECK(g[2].item<double>() == Approx(-std::exp(0.1) * 0.3 / 4).epsilon(1e-10));
    CHECK(g[3].item<double>() == Approx(-std::exp(-0.4) * 2.0 / 4).epsilon(1e-10));
  }
}
