// CQL: one update on a tiny batch against the formulas recomputed here element by element in
// double from the networks' outputs (actor loss, entropy-temperature step, deterministic TD target,
// the conservative term over 3N sampled actions and the Lagrange step); the method learns a
// one-step toy task; checkpoints restore it.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

#include "cec/baselines/robomimic/cql.h"
#include "cec/core/error.h"
#include "robomimic_fixtures.h"

using namespace cec::baselines;
using namespace cec::baselines::robomimic;

namespace {

CqlOptions tiny_cql() {
  CqlOptions o;
  o.observations = {{"x", {2}, cec::core::DType::kFloat32}};
  o.action_dim = 2;
  o.actor_layers = {8};
  o.critic_layers = {8};
  o.cql_samples = 3;
  o.batch = 4;
  return o;
}

double q_of(ObsMlp& q, const torch::Tensor& x, const torch::Tensor& a) {
  return q->forward({{"x", x.unsqueeze(0)}}, a.unsqueeze(0), nullptr).item<double>();
}

// tanh(u), u = mean + std eps, and its log-density: a diagonal Normal at u with the tanh Jacobian.
std::pair<torch::Tensor, double> tanh_gaussian(const torch::Tensor& mean, const torch::Tensor& std,
                                               const torch::Tensor& eps) {
  double lp = 0;
  std::vector<float> a;
  for (int64_t j = 0; j < mean.size(0); ++j) {
    const double m = mean[j].item<double>(), s = std[j].item<double>();
    const double u = m + s * eps[j].item<double>(), t = std::tanh(u);
    lp += -0.5 * ((u - m) / s) * ((u - m) / s) - std::log(s * std::sqrt(2 * M_PI)) - std::log(1 - t * t + 1e-6);
    a.push_back(static_cast<float>(t));
  }
  return {torch::tensor(a), lp};
}

}  // namespace

TEST_CASE("cql update matches the actor, entropy, TD and conservative formulas computed by hand",
          "[robomimic][cql]") {
  const auto o = tiny_cql();
  Cql algo(o, 1), before(o, 1);  // same seed: `before` keeps the pre-update networks
  {
    torch::NoGradGuard no_grad;
    algo.log_alpha().fill_(0.3);
    before.log_alpha().fill_(0.3);
  }
  cec::core::Rng data_rng(2);
  auto gen = torch_generator(data_rng);
  const int64_t B = o.batch, N = o.cql_samples, A = o.action_dim;
  TransitionBatch b;
  b.obs["x"] = torch::rand({B, 2}, gen) * 2 - 1;
  b.next_obs["x"] = torch::rand({B, 2}, gen) * 2 - 1;
  b.actions = torch::rand({B, A}, gen) * 1.6 - 0.8;
  b.rewards = torch::tensor({0.0f, 1.0f, 0.5f, 0.0f});
  b.dones = torch::tensor({0.0f, 1.0f, 0.0f, 0.0f});
  cec::core::Rng rng(3);
  const auto d = algo.draw(B, rng);
  const auto m = algo.update_on(b, d, rng);

  torch::NoGradGuard no_grad;
  const auto& xs = b.obs.at("x");
  const auto& xn = b.next_obs.at("x");
  // Actor and temperature, with the networks before the update.
  const auto pi0 = before.actor()->forward(b.obs, nullptr);
  double actor_loss = 0, mean_lp = 0;
  for (int64_t i = 0; i < B; ++i) {
    const auto [a, lp] = tanh_gaussian(pi0.mean[i], pi0.std[i], d.eps_actor[i]);
    const double q = std::min(q_of(before.critics()[0], xs[i], a), q_of(before.critics()[1], xs[i], a));
    actor_loss += (std::exp(0.3) * lp - q) / B;
    mean_lp += lp / B;
  }
  CHECK(m.at("alpha") == Approx(std::exp(0.3)));
  CHECK(m.at("actor_loss") == Approx(actor_loss).epsilon(1e-4));
  CHECK(m.at("alpha_loss") == Approx(-0.3 * (mean_lp - A)).epsilon(1e-4));
  // Adam's first step moves log alpha by lr against the sign of d L_alpha / d log alpha.
  const double g_alpha = -(mean_lp - A);
  CHECK(algo.log_alpha().item<double>() == Approx(0.3 - o.lr_actor * (g_alpha > 0 ? 1 : -1)).margin(1e-7));

  // Critics: the actor after its step, critics and targets before theirs.
  const auto pi = algo.actor()->forward(b.obs, nullptr);
  const auto pi_next = algo.actor()->forward(b.next_obs, nullptr);
  std::vector<double> y(B);
  double y_mean = 0;
  for (int64_t i = 0; i < B; ++i) {
    const auto a_next = tanh_gaussian(pi_next.mean[i], pi_next.std[i], d.eps_backup[i]).first;
    const double q = std::min(q_of(before.target_critics()[0], xn[i], a_next),
                              q_of(before.target_critics()[1], xn[i], a_next));
    y[i] = b.rewards[i].item<double>() + (1 - b.dones[i].item<double>()) * o.gamma * q;
    y_mean += y[i] / B;
  }
  CHECK(m.at("q_target") == Approx(y_mean).epsilon(1e-4));
  double mean_gap = 0;
  for (int c = 0; c < 2; ++c) {
    auto& q = before.critics()[c];
    double lse_mean = 0, q_mean = 0, td = 0;
    for (int64_t i = 0; i < B; ++i) {
      std::vector<double> terms;
      for (int64_t j = 0; j < N; ++j) {
        terms.push_back(q_of(q, xs[i], d.rand_actions[i][j]) - A * std::log(0.5));
        const auto [an, lpn] = tanh_gaussian(pi_next.mean[i], pi_next.std[i], d.eps_next[i][j]);
        terms.push_back(q_of(q, xs[i], an) - lpn);  // next-policy actions, evaluated at s
        const auto [ac, lpc] = tanh_gaussian(pi.mean[i], pi.std[i], d.eps_current[i][j]);
        terms.push_back(q_of(q, xs[i], ac) - lpc);
      }
      const double top = *std::max_element(terms.begin(), terms.end());
      double sum = 0;
      for (double t : terms) sum += std::exp(t - top);
      lse_mean += (top + std::log(sum)) / B;  // not normalised by log(3N)
      const double qd = q_of(q, xs[i], b.actions[i]);
      q_mean += qd / B;
      td += (qd - y[i]) * (qd - y[i]) / B;
    }
    const double gap = o.min_q_weight * (lse_mean - q_mean) - o.target_q_gap;
    mean_gap += gap / 2;
    const auto k = std::to_string(c);
    CHECK(m.at("cql_gap" + k) == Approx(gap).epsilon(1e-4));
    CHECK(m.at("td" + k + "_loss") == Approx(td).epsilon(1e-4));
    CHECK(m.at("critic" + k + "_loss") == Approx(td + 1.0 * gap).epsilon(1e-4));  // alpha' = exp(0)
  }
  CHECK(m.at("alpha_prime") == Approx(1.0));
  CHECK(m.at("alpha_prime_loss") == Approx(-mean_gap).epsilon(1e-4));
  // The dual step: d(-alpha' mean gap)/d log alpha' = -mean gap.
  CHECK(algo.log_alpha_prime().item<double>() == Approx(o.lr_critic * (mean_gap > 0 ? 1 : -1)).margin(1e-7));
  // Targets moved by tau toward the stepped critics.
  const auto t0 = algo.target_critics()[0]->parameters()[0], c0 = algo.critics()[0]->parameters()[0],
             t0_before = before.target_critics()[0]->parameters()[0];
  CHECK(torch::allclose(t0, (1 - o.tau) * t0_before + o.tau * c0, 1e-6, 1e-7));
}

TEST_CASE("cql greedy action moves to the rewarded action of a one-step task", "[robomimic][cql]") {
  const auto data = cec::test::one_step_bandit(6);
  auto o = tiny_cql();
  o.observations = {{"x", {1}, cec::core::DType::kFloat32}};
  o.action_dim = 1;
  o.actor_layers = {32, 32};
  o.critic_layers = {32, 32};
  o.cql_samples = 10;
  o.lr_actor = 1e-2;
  o.lr_critic = 1e-2;
  o.batch = 64;
  Cql algo(o, 6);
  algo.prepare(data);
  const int64_t runs = 8;
  const ObsMap obs{{"x", torch::linspace(-0.9, 0.9, runs).unsqueeze(1)}};
  const auto start = torch::ones({runs}, torch::kBool);
  auto initial = algo.make_eval_policy({});
  initial->begin(runs, 0);
  const double err0 = (initial->act(obs, start) - 0.5).abs().mean().item<double>();

  cec::core::Rng rng(7);
  double first = 0, last = 0;
  for (int step = 0; step < 200; ++step) {
    const double l = algo.update(data, rng).at("td0_loss");
    if (step < 20) first += l / 20;
    if (step >= 180) last += l / 20;
  }
  CHECK(last < first);
  auto policy = algo.make_eval_policy({});
  policy->begin(runs, 0);
  const double err = (policy->act(obs, start) - 0.5).abs().max().item<double>();
  CHECK(err < 0.2);
  CHECK(err < err0);
}

TEST_CASE("cql checkpoints restore the networks and temperatures, bad options name their key", "[robomimic][cql]") {
  auto o = tiny_cql();
  o.observations = {{"x", {1}, cec::core::DType::kFloat32}};
  o.action_dim = 1;
  const auto data = cec::test::one_step_bandit(1);
  Cql a(o, 1), b(o, 2);
  cec::core::Rng rng(1);
  a.update(data, rng);
  torch::serialize::OutputArchive out;
  a.save(out);
  std::stringstream ss;
  out.save_to(ss);
  torch::serialize::InputArchive in;
  in.load_from(ss);
  b.load(in);
  CHECK(torch::equal(a.log_alpha(), b.log_alpha()));
  CHECK(torch::equal(a.log_alpha_prime(), b.log_alpha_prime()));
  const ObsMap obs{{"x", torch::tensor({{0.1f}})}};
  auto pa = a.make_eval_policy({false, 3, "cql"}), pb = b.make_eval_policy({false, 3, "cql"});
  pa->begin(1, 0);
  pb->begin(1, 0);
  CHECK(torch::equal(pa->act(obs, torch::tensor({true})), pb->act(obs, torch::tensor({true}))));

  torch::serialize::OutputArchive partial;
  write_module(partial, "actor", *a.actor());
  std::stringstream ps;
  partial.save_to(ps);
  torch::serialize::InputArchive pin;
  pin.load_from(ps);
  CHECK_THROWS_WITH(b.load(pin), Catch::Contains("critic0"));

  auto bad = tiny_cql();
  bad.target_q_gap = -1;
  CHECK_THROWS_WITH(make_cql(bad, 0), Catch::Contains("target_q_gap"));
}
