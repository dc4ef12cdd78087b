// GMM head: the mixture log-density against a hand-written log-sum-exp of diagonal Gaussians,
// the output constraints, low-noise evaluation and full sampling statistics.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "cec/core/error.h"
#include "models/gmm_head.h"
#include "models/script_writer.h"
#include "script_parity.h"

using namespace cec::models;

namespace {
// log p(a) computed element by element in double, independently of the head's tensor code.
double mixture_log_density(const torch::Tensor& mix_k, const torch::Tensor& mu_ka, const torch::Tensor& s_ka,
                           const torch::Tensor& a_a) {
  const auto mix = mix_k.to(torch::kDouble).contiguous(), mu = mu_ka.to(torch::kDouble).contiguous(),
             s = s_ka.to(torch::kDouble).contiguous(), a = a_a.to(torch::kDouble).contiguous();
  const int64_t K = mu.size(0), A = mu.size(1);
  double mmax = -1e300;
  for (int64_t k = 0; k < K; ++k) mmax = std::max(mmax, mix[k].item<double>());
  double z = 0;
  for (int64_t k = 0; k < K; ++k) z += std::exp(mix[k].item<double>() - mmax);
  std::vector<double> terms;
  for (int64_t k = 0; k < K; ++k) {
    double t = mix[k].item<double>() - mmax - std::log(z);
    for (int64_t j = 0; j < A; ++j) {
      const double m = mu[k][j].item<double>(), sd = s[k][j].item<double>(), x = a[j].item<double>();
      t += std::log(std::exp(-0.5 * (x - m) * (x - m) / (sd * sd)) / (sd * std::sqrt(2 * M_PI)));
    }
    terms.push_back(t);
  }
  const double tmax = *std::max_element(terms.begin(), terms.end());
  double acc = 0;
  for (double t : terms) acc += std::exp(t - tmax);
  return tmax + std::log(acc);
}
}  // namespace

TEST_CASE("gmm log_prob equals an elementwise log-sum-exp of diagonal Gaussian densities") {
  torch::manual_seed(3);
  GmmHead head(12, GmmHeadOptions().action_dim(3).modes(4).hidden(16));
  const auto x = torch::randn({2, 5, 12});
  const auto p = head->forward(x);
  REQUIRE(p.means_nka.sizes() == torch::IntArrayRef({2, 5, 4, 3}));
  REQUIRE(p.mix_logits_nk.sizes() == torch::IntArrayRef({2, 5, 4}));
  const auto actions = torch::rand({2, 5, 3}) * 2 - 1;
  const auto lp = head->log_prob(p, actions);
  REQUIRE(lp.sizes() == torch::IntArrayRef({2, 5}));
  for (int64_t b = 0; b < 2; ++b)
    for (int64_t t = 0; t < 5; ++t) {
      const double want = mixture_log_density(p.mix_logits_nk[b][t], p.means_nka[b][t], p.scales_nka[b][t], actions[b][t]);
      REQUIRE(lp[b][t].item<double>() == Approx(want).epsilon(1e-5).margin(1e-4));
    }

  // Hand-made, well separated modes with scales far from 1, in double: tight agreement.
  HeadParams q;
  q.mix_logits_nk = torch::tensor({0.3, -1.0, 2.0}, torch::kDouble).view({1, 3});
  q.means_nka = torch::tensor({-0.5, 0.2, 0.0, 0.9, 0.7, -0.7}, torch::kDouble).view({1, 3, 2});
  q.scales_nka = torch::tensor({0.05, 0.3, 1.5, 0.01, 0.2, 0.2}, torch::kDouble).view({1, 3, 2});
  GmmHead h2(4, GmmHeadOptions().action_dim(2).modes(3));
  for (const auto& a : {std::vector<double>{-0.45, 0.1}, std::vector<double>{0.0, 0.9}, std::vector<double>{0.9, -0.9}}) {
    const auto at = torch::tensor(a, torch::kDouble).view({1, 2});
    const double want = mixture_log_density(q.mix_logits_nk[0], q.means_nka[0], q.scales_nka[0], at[0]);
    REQUIRE(h2->log_prob(q, at)[0].item<double>() == Approx(want).epsilon(1e-10));
  }
}

TEST_CASE("gmm means are tanh-bounded and scales at least min_scale") {
  torch::manual_seed(4);
  GmmHead head(8, GmmHeadOptions().action_dim(2).modes(5).hidden(8).mean_last_layer_gain(1.0));
  const auto p = head->forward(torch::randn({64, 8}) * 100);
  REQUIRE(p.means_nka.abs().max().item<double>() <= 1.0);
  REQUIRE(p.scales_nka.min().item<double>() >= 1e-4 * (1 - 1e-6));
  // softplus + 1e-4 reaches its floor only for very negative raw scales: none of these are 0.
  REQUIRE(torch::isfinite(head->log_prob(p, torch::zeros({64, 2}))).all().item<bool>());
}

TEST_CASE("gmm low-noise evaluation returns a mode's mean") {
  GmmHead head(4, GmmHeadOptions().action_dim(3).modes(5));
  HeadParams p;
  p.means_nka = torch::linspace(-0.9, 0.9, 15).view({1, 5, 3}).expand({6, 5, 3}).contiguous();
  p.scales_nka = torch::full({6, 5, 3}, 0.5f);  // large: low-noise must ignore them
  p.mix_logits_nk = torch::zeros({6, 5});
  p.mix_logits_nk[0][2] = 50.0;  // row 0 is (numerically) always mode 2
  cec::core::Rng rng(11);
  std::vector<int> hits(5, 0);
  for (int rep = 0; rep < 40; ++rep) {
    const auto a = head->act(p, /*low_noise=*/true, rng);
    REQUIRE(a.sizes() == torch::IntArrayRef({6, 3}));
    REQUIRE((a[0] - p.means_nka[0][2]).abs().max().item<double>() < 1e-3);
    for (int64_t n = 0; n < 6; ++n) {
      int found = -1;
      for (int k = 0; k < 5; ++k)
        if ((a[n] - p.means_nka[n][k]).abs().max().item<double>() < 1e-3) found = k;
      REQUIRE(found >= 0);
      if (n > 0) hits[found]++;
    }
  }
  // Uniform weights on rows 1..5: every mode shows up.
  for (int k = 0; k < 5; ++k) REQUIRE(hits[k] > 0);
}

TEST_CASE("gmm full sampling matches the mixture's moments") {
  GmmHead head(4, GmmHeadOptions().action_dim(1).modes(2));
  const int64_t n = 20000;
  HeadParams p;
  p.means_nka = torch::tensor({-0.5f, 0.5f}).view({1, 2, 1}).expand({n, 2, 1});
  p.scales_nka = torch::tensor({0.1f, 0.2f}).view({1, 2, 1}).expand({n, 2, 1});
  p.mix_logits_nk = torch::tensor({std::log(0.25f), std::log(0.75f)}).view({1, 2}).expand({n, 2});
  cec::core::Rng rng(5);
  const auto a = head->act(p, /*low_noise=*/false, rng).squeeze(-1).to(torch::kDouble);
  const double mean = 0.25 * -0.5 + 0.75 * 0.5;
  const double var = 0.25 * (0.01 + 0.25) + 0.75 * (0.04 + 0.25) - mean * mean;
  REQUIRE(a.mean().item<double>() == Approx(mean).margin(0.01));
  REQUIRE(a.var().item<double>() == Approx(var).margin(0.01));
  cec::core::Rng again(5);
  REQUIRE(torch::equal(head->act(p, false, again).squeeze(-1).to(torch::kDouble), a));
}

TEST_CASE("gmm log_prob rejects wrong shapes and non-finite actions") {
  GmmHead head(4, GmmHeadOptions().action_dim(2).modes(3).hidden(8));
  const auto p = head->forward(torch::randn({3, 4}));
  REQUIRE_THROWS_AS(head->log_prob(p, torch::zeros({3, 3})), cec::InputError);
  auto bad = torch::zeros({3, 2});
  bad[1][0] = std::nan("");
  REQUIRE_THROWS_WITH(head->log_prob(p, bad), Catch::Contains("finite"));
}

TEST_CASE("gmm head: the TorchScript twins equal forward and mode_mean", "[export]") {
  for (int64_t layers : {1, 2}) {
    torch::manual_seed(8);
    GmmHead head(12, GmmHeadOptions().action_dim(2).modes(3).hidden(16).layers(layers).mean_last_layer_gain(1.0));
    script::Writer W(*head, "head.");
    W.line(0, "def forward(self, h: Tensor) -> Dict[str, Tensor]:");
    gmm_head_script(W, head->options(), 1, "h", "head");
    W.line(1, "return params");
    W.line(0, "def action_of(self, params: Dict[str, Tensor]) -> Tensor:");
    gmm_mode_mean_script(W, head->options(), 1);
    auto m = cec::models_test::compile_script(*head, "head.", W.str());
    for (int64_t n : {1, 4, 9}) {
      const auto h = torch::randn({n, 12}) * 2.0;
      const auto native = head->forward(h);
      const auto params = m.forward({h});
      const auto d = params.toGenericDict();
      cec::models_test::check_parity("gmm_head/means", native.means_nka, d.at("means").toTensor());
      cec::models_test::check_parity("gmm_head/scales", native.scales_nka, d.at("scales").toTensor());
      cec::models_test::check_parity("gmm_head/mix_logits", native.mix_logits_nk, d.at("mix_logits").toTensor());
      cec::models_test::check_parity("gmm_head/mode_mean", head->mode_mean(native),
                                     m.run_method("action_of", params).toTensor());
    }
  }
}
