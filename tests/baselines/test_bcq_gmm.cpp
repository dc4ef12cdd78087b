// BCQ with robomimic's learned obs-conditioned GMM prior (`prior: gmm`, its MH low-dim setting): the
// single-sample KL estimate against a hand computation (2 modes, 1-D latent, hand-set prior), the
// log-variance clamp, draws from the prior picking modes in proportion to the weights with each
// mode's mean and std, training steps that lower the VAE loss, the checkpoint round trip and the
// option errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

#include "cec/baselines/robomimic/bcq.h"
#include "cec/core/yaml_bind.h"
#include "cec/core/error.h"
#include "robomimic_fixtures.h"

using namespace cec::baselines;
using namespace cec::baselines::robomimic;

namespace {

BcqOptions tiny_gmm() {
  BcqOptions o;
  o.observations = {{"x", {1}, cec::core::DType::kFloat32}};
  o.action_dim = 1;
  o.critic_layers = {8};
  o.vae_layers = {8};
  o.latent_dim = 1;
  o.batch = 8;
  o.prior = BcqPrior::kGmm;
  o.prior_modes = 2;
  o.prior_layers = {};  // one linear layer: hand-set below
  return o;
}


double log_normal(double x, double mu, double sigma) {
  return -0.5 * std::log(2 * M_PI) - std::log(sigma) - (x - mu) * (x - mu) / (2 * sigma * sigma);
}

}  // namespace

TEST_CASE("bcq gmm prior: the single-sample KL estimate matches a hand computation", "[robomimic][bcq][gmm]") {
  Bcq algo(tiny_gmm(), 1);
  auto vae = algo.vae();
  REQUIRE(vae->gmm());
  // The prior's one linear layer ignores x: outputs (mu_1, mu_2, logvar_1, logvar_2, logit_1,
  // logit_2) = (-1, 1, log 0.25, log 4, log 0.3, log 0.7): w = (0.3, 0.7), sigma = (0.5, 2).
  {
    torch::NoGradGuard no_grad;
    auto params = vae->named_parameters();
    params["prior.linear0.weight"].zero_();
    params["prior.linear0.bias"].copy_(
        torch::tensor({-1.0, 1.0, std::log(0.25), std::log(4.0), std::log(0.3), std::log(0.7)}, torch::kFloat32));
  }
  const ObsMap obs{{"x", torch::tensor({{0.4f}})}};
  const auto prior = vae->prior(obs, nullptr);
  CHECK(torch::allclose(prior.log_weights.exp(), torch::tensor({{0.3f, 0.7f}})));
  // q(z | s, a) = N(0.3, 0.5^2), z = 0.8.
  const double mu_q = 0.3, s_q = 0.5, z = 0.8;
  const double by_hand = log_normal(z, mu_q, s_q) -
                         std::log(0.3 * std::exp(log_normal(z, -1.0, 0.5)) + 0.7 * std::exp(log_normal(z, 1.0, 2.0)));
  const auto kl = gmm_kl_estimate(torch::tensor({{mu_q}}, torch::kFloat32),
                                  torch::tensor({{std::log(s_q * s_q)}}, torch::kFloat32),
                                  torch::tensor({{z}}, torch::kFloat32), prior);
  REQUIRE(kl.sizes() == torch::IntArrayRef({1}));
  CHECK(kl.item<double>() == Approx(by_hand).epsilon(1e-5));
  CHECK(gmm_log_prob(prior, torch::tensor({{z}}, torch::kFloat32)).item<double>() ==
        Approx(std::log(0.3 * std::exp(log_normal(z, -1.0, 0.5)) + 0.7 * std::exp(log_normal(z, 1.0, 2.0)))).epsilon(1e-5));

  // Log-variances are clamped to [-8, 30], the prior's and the encoder's.
  {
    torch::NoGradGuard no_grad;
    auto params = vae->named_parameters();
    params["prior.linear0.bias"].copy_(torch::tensor({0.0, 0.0, -20.0, 40.0, 0.0, 0.0}, torch::kFloat32));
    params["encoder.linear1.weight"].zero_();
    params["encoder.linear1.bias"].copy_(torch::tensor({0.0, -50.0}, torch::kFloat32));
  }
  const auto clamped = vae->prior(obs, nullptr);
  CHECK(clamped.logvars[0][0][0].item<double>() == -8.0);
  CHECK(clamped.logvars[0][1][0].item<double>() == 30.0);
  CHECK(vae->encode(obs, torch::tensor({{0.1f}}), nullptr).second.item<double>() == -8.0);

  // Fixed weights (prior_learn_weights: false): 1 / K each, no logits in the output.
  auto fixed = tiny_gmm();
  fixed.prior_modes = 3;
  fixed.prior_learn_weights = false;
  Bcq f(fixed, 1);
  CHECK(f.vae()->named_parameters()["prior.linear0.bias"].size(0) == 2 * 3 * 1);
  CHECK(torch::allclose(f.vae()->prior(obs, nullptr).log_weights.exp(), torch::full({1, 3}, 1.0 / 3)));
}

TEST_CASE("bcq gmm prior: draws pick the modes in proportion to the weights, each with its mean and std",
          "[robomimic][bcq][gmm]") {
  // 2 modes of a 2-D latent, w = (0.2, 0.8); dim 0 separates the modes (-6 vs +6).
  GmmPriorParams p;
  p.means = torch::tensor({{{-6.0f, 1.0f}, {6.0f, -2.0f}}});
  const auto sigma = torch::tensor({{{0.5f, 0.2f}, {1.5f, 0.7f}}});
  p.logvars = 2 * sigma.log();
  p.log_weights = torch::tensor({{0.2f, 0.8f}}).log();
  const int64_t n = 10000;
  cec::core::Rng rng(42);
  const auto noise = torch::randn({1, n, 3}, torch_generator(rng));
  const auto z = sample_gmm_prior(p, noise)[0];  // [n, 2]
  REQUIRE(z.sizes() == torch::IntArrayRef({n, 2}));
  const auto in0 = z.select(1, 0) < 0;
  const double frac0 = in0.to(torch::kFloat64).mean().item<double>();
  CHECK(frac0 == Approx(0.2).margin(0.015));  // ~3.7 standard errors
  for (int64_t k = 0; k < 2; ++k) {
    const auto zk = z.index({k == 0 ? in0 : in0.logical_not()}).to(torch::kFloat64);
    for (int64_t d = 0; d < 2; ++d) {
      INFO("mode " << k << " dim " << d);
      CHECK(zk.select(1, d).mean().item<double>() == Approx(p.means[0][k][d].item<double>()).margin(0.06));
      CHECK(zk.select(1, d).std().item<double>() == Approx(sigma[0][k][d].item<double>()).margin(0.05));
    }
  }
  // The same noise, the same draws; a different row's prior is used for that row's noise.
  CHECK(torch::equal(sample_gmm_prior(p, noise)[0], z));
  GmmPriorParams two{torch::cat({p.means, p.means + 10}), torch::cat({p.logvars, p.logvars}),
                     torch::cat({p.log_weights, p.log_weights})};
  const auto z2 = sample_gmm_prior(two, torch::cat({noise, noise}));
  CHECK(torch::allclose(z2[1], z + 10, 1e-5, 1e-4));
  CHECK_THROWS_WITH(sample_gmm_prior(p, torch::zeros({1, 4, 2})), Catch::Contains("latent_dim + 1"));
}

TEST_CASE("bcq gmm prior: training lowers the VAE loss, checkpoints restore the actions, options name their key",
          "[robomimic][bcq][gmm]") {
  const auto data = cec::test::one_step_bandit(3);
  auto o = tiny_gmm();
  o.latent_dim = 2;
  o.vae_layers = {32, 32};
  o.critic_layers = {32};
  o.prior_layers = {32};
  o.prior_modes = 4;
  o.lr_vae = 3e-3;
  o.lr_critic = 3e-3;
  o.batch = 64;
  o.eval_samples = 16;
  Bcq a(o, 5);
  a.prepare(data);
  cec::core::Rng rng(9);
  double first = 0, last = 0;
  for (int step = 0; step < 150; ++step) {
    const auto m = a.update(data, rng);
    REQUIRE(std::isfinite(m.at("kl")));
    if (step < 15) first += m.at("vae_loss") / 15;
    if (step >= 135) last += m.at("vae_loss") / 15;
  }
  INFO("vae loss first " << first << ", last " << last);
  CHECK(last < first);

  torch::serialize::OutputArchive out;
  a.save(out);
  std::stringstream ss;
  out.save_to(ss);
  Bcq b(o, 6);
  torch::serialize::InputArchive in;
  in.load_from(ss);
  b.load(in);
  auto pa = a.vae()->named_parameters(), pb = b.vae()->named_parameters();
  REQUIRE(pa.contains("prior.linear1.bias"));
  for (const auto& kv : pa) CHECK(torch::equal(kv.value(), pb[kv.key()]));
  const ObsMap obs{{"x", torch::tensor({{0.1f}, {-0.6f}, {0.9f}})}};
  auto qa = a.make_eval_policy({true, 3, "bcq"}), qb = b.make_eval_policy({true, 3, "bcq"});
  qa->begin(3, 0);
  qb->begin(3, 0);
  for (int t = 0; t < 3; ++t) {
    const auto act_a = qa->act(obs, torch::ones({3}, torch::kBool)), act_b = qb->act(obs, torch::ones({3}, torch::kBool));
    CHECK(torch::equal(act_a, act_b));
  }
  // A prior: gaussian checkpoint (no prior entries) does not load into prior: gmm.
  auto gauss = o;
  gauss.prior = BcqPrior::kGaussian;
  Bcq g(gauss, 1), g2(gauss, 2), gm(o, 1);
  torch::serialize::OutputArchive gout;
  g.save(gout);
  std::stringstream gs;
  gout.save_to(gs);
  torch::serialize::InputArchive gin;
  gin.load_from(gs);
  CHECK_THROWS_WITH(gm.load(gin), Catch::Contains("vae"));
  std::stringstream gs2;
  gout.save_to(gs2);
  torch::serialize::InputArchive gin2;
  gin2.load_from(gs2);
  CHECK_NOTHROW(g2.load(gin2));

  auto bad = o;
  CHECK_THROWS_WITH(cec::config::from_yaml(YAML::Load("prior: mog\n"), bad, "bcq", "bcq.yaml"),
                    Catch::Contains("bcq.yaml") && Catch::Contains("'bcq.prior'") && Catch::Contains("one of: gaussian, gmm") &&
                        Catch::Contains("mog"));
  cec::config::from_yaml(YAML::Load("prior: gmm\n"), bad, "bcq", "bcq.yaml");
  CHECK(bad.prior == BcqPrior::kGmm);
  CHECK(cec::config::to_yaml(bad)["prior"].as<std::string>() == "gmm");
  bad = o;
  bad.prior_modes = 0;
  CHECK_THROWS_WITH(make_bcq(bad, 0), Catch::Contains("prior_modes"));
  bad = o;
  bad.prior_layers = {0};
  CHECK_THROWS_WITH(make_bcq(bad, 0), Catch::Contains("prior_layers"));
}
