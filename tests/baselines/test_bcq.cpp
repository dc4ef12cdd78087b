// BCQ: the critic target (lambda-mix of min and max over the target ensemble, then max over the
// proposals) and the evaluation's argmax over Q_1 alone against hand computations with hand-set
// linear critics; the update wires the target to the rewards, dones and target critics; the method
// learns a one-step toy task; checkpoints restore it.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

#include "cec/baselines/robomimic/bcq.h"
#include "cec/core/error.h"
#include "robomimic_fixtures.h"

using namespace cec::baselines;
using namespace cec::baselines::robomimic;

namespace {

BcqOptions tiny_bcq() {
  BcqOptions o;
  o.observations = {{"x", {1}, cec::core::DType::kFloat32}};
  o.action_dim = 1;
  o.critic_layers = {};  // linear critics, Q(s, a) = w_x x + w_a a + b, set by hand below
  o.vae_layers = {8};
  o.latent_dim = 2;
  o.batch = 8;
  return o;
}

void set_linear(ObsMlp& q, double w_x, double w_a, double b) {
  torch::NoGradGuard no_grad;
  auto& l = q->linears().front();
  l->weight.copy_(torch::tensor({{static_cast<float>(w_x), static_cast<float>(w_a)}}));
  l->bias.fill_(b);
}

}  // namespace

TEST_CASE("bcq critic target mixes min and max over the ensemble, then takes the max over proposals",
          "[robomimic][bcq]") {
  Bcq algo(tiny_bcq(), 1);
  auto& targets = algo.target_critics();
  set_linear(targets[0], 0.0, 2.0, 0.0);   // Q'_1 = 2a
  set_linear(targets[1], 1.0, -1.0, 0.5);  // Q'_2 = x - a + 0.5
  const ObsMap next_obs{{"x", torch::tensor({{0.0f}, {1.0f}, {0.0f}})}};
  const auto proposals = torch::tensor({{0.5f, -1.0f, 0.2f}, {0.1f, 0.9f, -0.3f}, {0.5f, -1.0f, 0.2f}}).unsqueeze(-1);
  const auto rewards = torch::tensor({1.0f, 0.5f, 2.0f}), dones = torch::tensor({0.0f, 0.0f, 1.0f});
  const auto y = bcq_critic_target(targets, next_obs, proposals, rewards, dones, 0.75, 0.99, nullptr);
  // Row 0 (x = 0): v = 0.75 min + 0.25 max = 0.25, -1.125, 0.325 -> y = 1 + 0.99 * 0.325.
  // Row 1 (x = 1): v = 0.5, 0.9, 0 -> y = 0.5 + 0.99 * 0.9. Row 2 is done: y = r.
  CHECK(y[0].item<double>() == Approx(1.0 + 0.99 * 0.325));
  CHECK(y[1].item<double>() == Approx(0.5 + 0.99 * 0.9));
  CHECK(y[2].item<double>() == Approx(2.0));
}

TEST_CASE("bcq update regresses the critics on that target", "[robomimic][bcq]") {
  auto o = tiny_bcq();
  o.lr_vae = 1e-12;  // the VAE step must not move the proposals below
  Bcq algo(o, 2);
  // A decoder whose output ignores its inputs: every proposal is tanh(atanh(0.4)) = 0.4.
  {
    torch::NoGradGuard no_grad;
    for (auto& p : algo.vae()->named_parameters())
      if (p.key().find("decoder.linear1") != std::string::npos) p.value().zero_();
    for (auto& p : algo.vae()->named_parameters())
      if (p.key() == "decoder.linear1.bias") p.value().fill_(std::atanh(0.4));
  }
  set_linear(algo.target_critics()[0], 1.0, 1.0, 0.0);   // Q'_1(x, 0.4) = x + 0.4
  set_linear(algo.target_critics()[1], 0.0, -1.0, 1.0);  // Q'_2(x, 0.4) = 0.6
  TransitionBatch b;
  b.obs["x"] = torch::tensor({{0.3f}, {-0.9f}});
  b.next_obs["x"] = torch::tensor({{0.5f}, {0.0f}});
  b.actions = torch::tensor({{0.1f}, {-0.2f}});
  b.rewards = torch::tensor({0.0f, 1.0f});
  b.dones = torch::tensor({0.0f, 1.0f});
  cec::core::Rng rng(3);
  const auto m = algo.update_on(b, rng);
  // Row 0: Q' = (0.9, 0.6) -> v = 0.75 * 0.6 + 0.25 * 0.9; row 1 is done.
  const double y0 = 0.99 * (0.75 * 0.6 + 0.25 * 0.9), y1 = 1.0;
  CHECK(m.at("q_target") == Approx((y0 + y1) / 2).epsilon(1e-4));
  CHECK(m.count("critic0_loss") == 1);
  CHECK(m.count("critic1_loss") == 1);
  CHECK(m.at("loss") == Approx(m.at("vae_loss") + m.at("critic0_loss") + m.at("critic1_loss")));
}

TEST_CASE("bcq acts with the proposal Q_1 scores highest, the latents drawn from each run's generator",
          "[robomimic][bcq]") {
  auto o = tiny_bcq();
  o.eval_samples = 20;
  Bcq algo(o, 4);
  set_linear(algo.critics()[0], 0.0, 1.0, 0.0);   // Q_1 = a: the largest proposal wins
  set_linear(algo.critics()[1], 0.0, -1.0, 0.0);  // Q_2 = -a would pick the smallest
  const ObsMap obs{{"x", torch::tensor({{0.2f}, {-0.7f}})}};

  const uint64_t seed = 17;
  auto policy = algo.make_eval_policy({true, seed, "bcq"});
  policy->begin(2, 5);
  const auto action = policy->act(obs, torch::tensor({true, true}));
  REQUIRE(action.sizes() == torch::IntArrayRef({2, 1}));

  // Second path: run r's 20 proposals from its own generator, scored one by one.
  auto rngs = eval::run_rngs(seed, 2, 5);
  auto vae = algo.vae();
  vae->eval();
  torch::NoGradGuard no_grad;
  for (int64_t r = 0; r < 2; ++r) {
    const auto z = torch::randn({1, o.eval_samples, o.latent_dim}, torch_generator(rngs[r]));
    double best = -1e9, worst = 1e9, best_a = 0;
    for (int64_t j = 0; j < o.eval_samples; ++j) {
      const ObsMap one{{"x", obs.at("x")[r].unsqueeze(0)}};
      const auto a = vae->decode(one, z[0][j].unsqueeze(0), nullptr);
      const double q1 = algo.critics()[0]->forward(one, a, nullptr).item<double>();
      if (q1 > best) {
        best = q1;
        best_a = a.item<double>();
      }
      worst = std::min(worst, a.item<double>());
    }
    CHECK(action[r][0].item<double>() == Approx(best_a).margin(1e-6));
    CHECK(best_a > worst);  // not what Q_2 (or the ensemble's min) would choose
  }
}

TEST_CASE("bcq learns the rewarded action of a one-step task", "[robomimic][bcq]") {
  const auto data = cec::test::one_step_bandit(6);
  auto o = tiny_bcq();
  o.critic_layers = {32, 32};
  o.vae_layers = {32, 32};
  o.lr_critic = 3e-3;
  o.lr_vae = 3e-3;
  // The image setting's beta: with 0.5 (MH low-dim, paired there with the GMM prior) a Gaussian-
  // prior VAE of uniform 1-D actions collapses to their mean.
  o.kl_weight = 0.05;
  o.batch = 64;
  Bcq algo(o, 6);
  algo.prepare(data);
  cec::core::Rng rng(7);
  double first = 0, last = 0;
  for (int step = 0; step < 200; ++step) {
    const double l = algo.update(data, rng).at("vae_loss");
    if (step < 20) first += l / 20;
    if (step >= 180) last += l / 20;
  }
  CHECK(last < first);

  auto policy = algo.make_eval_policy({true, 1, "bcq"});
  const int64_t runs = 8;
  policy->begin(runs, 0);
  const auto x = torch::linspace(-0.9, 0.9, runs).unsqueeze(1);
  const auto a = policy->act({{"x", x}}, torch::ones({runs}, torch::kBool));
  CHECK((a - 0.5).abs().max().item<double>() < 0.2);
}

TEST_CASE("bcq checkpoints restore every network, bad options name their key", "[robomimic][bcq]") {
  const auto data = cec::test::one_step_bandit(1);
  Bcq a(tiny_bcq(), 1), b(tiny_bcq(), 2);
  cec::core::Rng rng(1);
  a.update(data, rng);
  torch::serialize::OutputArchive out;
  a.save(out);
  std::stringstream ss;
  out.save_to(ss);
  torch::serialize::InputArchive in;
  in.load_from(ss);
  b.load(in);
  for (size_t i = 0; i < 2; ++i) {
    auto pa = a.target_critics()[i]->parameters(), pb = b.target_critics()[i]->parameters();
    for (size_t k = 0; k < pa.size(); ++k) CHECK(torch::equal(pa[k], pb[k]));
  }
  const ObsMap obs{{"x", torch::tensor({{0.1f}})}};
  auto qa = a.make_eval_policy({}), qb = b.make_eval_policy({});
  qa->begin(1, 0);
  qb->begin(1, 0);
  CHECK(torch::equal(qa->act(obs, torch::tensor({true})), qb->act(obs, torch::tensor({true}))));

  auto wide = tiny_bcq();
  wide.vae_layers = {9};
  Bcq c(wide, 1);
  std::stringstream again;
  out.save_to(again);
  torch::serialize::InputArchive in2;
  in2.load_from(again);
  CHECK_THROWS_WITH(c.load(in2), Catch::Contains("vae"));

  // A non-finite critic loss throws before any critic is stepped.
  TransitionBatch nan_batch;
  nan_batch.obs["x"] = torch::zeros({2, 1});
  nan_batch.next_obs["x"] = torch::zeros({2, 1});
  nan_batch.actions = torch::zeros({2, 1});
  nan_batch.rewards = torch::full({2}, std::nan(""));
  nan_batch.dones = torch::zeros({2});
  const auto w_before = b.critics()[0]->parameters()[0].clone();
  CHECK_THROWS_WITH(b.update_on(nan_batch, rng), Catch::Contains("non-finite critic0 loss"));
  CHECK(torch::equal(b.critics()[0]->parameters()[0], w_before));

  auto bad = tiny_bcq();
  bad.ensemble_lambda = 1.5;
  CHECK_THROWS_WITH(make_bcq(bad, 0), Catch::Contains("ensemble_lambda"));
  auto no_next = data;
  no_next[0].next_obs.clear();
  CHECK_THROWS_AS(a.prepare(no_next), cec::InputError);
}
