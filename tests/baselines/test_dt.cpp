// Decision Transformer: the training samples (returns-to-go, timesteps, padding), the token
// layout (state token at 3t+1, causal conditioning), the masked loss, option and input errors,
// checkpoints, the evaluation policy's conditioning against a full forward, and a toy task learnt.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

#include "cec/core/yaml_bind.h"
#include "cec/baselines/rc/dt.h"
#include "cec/core/error.h"
#include "rc_fixtures.h"

using namespace cec::baselines;
using namespace cec::baselines::rc;

namespace {
using cec::test::kToyKey;
using cec::test::make_traj;
using cec::test::toy_obs;

// A tiny DT over a [3, 3, 3] symbolic view (raw planes), 3 actions.
DtOptions tiny_dt() {
  DtOptions o;
  o.model = cec::test::tiny_rc_model(o.model, 64, 96);
  o.batch_size = 4;
  o.optim.warmup_steps = 0;
  o.optim.lr = 3e-3;
  return o;
}

Dt& as_dt(std::unique_ptr<Algorithm>& a) { return dynamic_cast<Dt&>(*a); }

// The sub-batch of rows [0, T) of steps, one row.
RcSteps prefix(const RcSteps& s, int64_t T) {
  RcSteps o;
  for (const auto& [k, v] : s.obs) o.obs[k] = v.slice(1, 0, T);
  o.returns = s.returns.slice(1, 0, T);
  o.actions = s.actions.slice(1, 0, T);
  o.rewards = s.rewards.slice(1, 0, T);
  o.dones = s.dones.slice(1, 0, T);
  o.timesteps = s.timesteps.slice(1, 0, T);
  o.mask = s.mask.slice(1, 0, T);
  return o;
}
}  // namespace

TEST_CASE("dt samples: returns-to-go, timesteps 0..T-1, right zero-padding, mask = loss mask", "[rc][dt]") {
  cec::core::Rng rng(1);
  std::vector<Trajectory> data{make_traj({1, 0, 2}, rng), make_traj({0, 0, 1, 0, 3}, rng)};
  const auto b = dt_batch(data, {0, 1, 0}, kToyKey);
  const auto& s = b.steps;
  REQUIRE(s.returns.sizes() == torch::IntArrayRef({3, 5}));
  REQUIRE(torch::equal(s.returns[0], torch::tensor({3.f, 2.f, 2.f, 0.f, 0.f})));
  REQUIRE(torch::equal(s.returns[1], torch::tensor({4.f, 4.f, 4.f, 3.f, 3.f})));
  REQUIRE(torch::equal(s.timesteps[0], torch::tensor({0, 1, 2, 0, 0}, torch::kLong)));
  REQUIRE(torch::equal(s.timesteps[1], torch::arange(5, torch::kLong)));
  REQUIRE(torch::equal(s.mask[0], torch::tensor({true, true, true, false, false})));
  REQUIRE(torch::equal(b.loss_mask, s.mask));
  REQUIRE(torch::equal(s.actions[1], data[1].actions));
  REQUIRE(torch::equal(s.actions[0].slice(0, 0, 3), data[0].actions));
  REQUIRE((s.actions[0].slice(0, 3) == 0).all().item<bool>());
  REQUIRE(torch::equal(s.obs.at(kToyKey)[2].slice(0, 0, 3), data[0].obs.at(kToyKey)));
  REQUIRE((s.obs.at(kToyKey)[0].slice(0, 3) == 0).all().item<bool>());
  REQUIRE(torch::equal(returns_to_go(torch::tensor({0.5f, -1.f, 2.f})), torch::tensor({1.5f, 1.f, 2.f})));

  cec::core::Rng r1(7), r2(7);
  const auto x = sample_dt_batch(data, 16, kToyKey, r1);
  const auto y = sample_dt_batch(data, 16, kToyKey, r2);
  REQUIRE(torch::equal(x.steps.returns, y.steps.returns));
  const auto lengths = x.steps.mask.sum(1);
  REQUIRE(((lengths == 3) | (lengths == 5)).all().item<bool>());
  REQUIRE((lengths == 3).any().item<bool>());
  REQUIRE((lengths == 5).any().item<bool>());

  Trajectory bad = data[0];
  bad.obs.clear();
  data.push_back(bad);
  REQUIRE_THROWS_AS(dt_batch(data, {2}, kToyKey), cec::InputError);
}

TEST_CASE("dt layout: state token of step t at 3t+1, logits_t see R_t, s_t and earlier, not a_t", "[rc][dt]") {
  cec::core::Rng rng(2);
  std::vector<Trajectory> data{make_traj({0, 1, 0, 0, 2}, rng)};
  auto algo = make_dt(tiny_dt(), 11);
  auto model = as_dt(algo).model();
  model->eval();
  torch::NoGradGuard no_grad;
  const auto steps = dt_batch(data, {0}, kToyKey).steps;
  const auto logits = model->forward(steps);

  // Tokens interleave (R_t, s_t, a_t), each with the timestep embedding of t.
  const auto [tokens, mask] = model->step_tokens(steps);
  const auto& t = steps.timesteps;
  const auto feat = model->state_features(steps.obs);
  REQUIRE(torch::allclose(tokens.slice(1, 0, 15, 3), model->embed_returns(steps.returns, t)));
  REQUIRE(torch::allclose(tokens.slice(1, 1, 15, 3), model->embed_states(feat, t)));
  REQUIRE(torch::allclose(tokens.slice(1, 2, 15, 3), model->embed_actions(steps.actions, t)));
  const auto hidden = model->transform(tokens, mask).hidden_blw;
  for (int64_t s = 0; s < 5; ++s) {
    REQUIRE(model->state_token(s) == 3 * s + 1);
    REQUIRE(torch::allclose(logits[0][s], model->action_logits(hidden[0][3 * s + 1]), 1e-6, 1e-6));
  }

  auto changed = [&](const RcSteps& other, int64_t s) {
    return !torch::allclose(model->forward(other)[0][s], logits[0][s], 1e-6, 1e-6);
  };
  RcSteps a = steps;
  a.actions = steps.actions.clone();
  a.actions[0][2] = (steps.actions[0][2].item<int64_t>() + 1) % 3;
  for (int64_t s = 0; s <= 2; ++s) REQUIRE_FALSE(changed(a, s));
  REQUIRE(changed(a, 3));
  RcSteps r = steps;
  r.returns = steps.returns.clone();
  r.returns[0][2] += 5.0f;
  for (int64_t s = 0; s <= 1; ++s) REQUIRE_FALSE(changed(r, s));
  REQUIRE(changed(r, 2));
  RcSteps o = steps;
  o.obs[kToyKey] = steps.obs.at(kToyKey).clone();
  o.obs[kToyKey][0][2].fill_(1);
  for (int64_t s = 0; s <= 1; ++s) REQUIRE_FALSE(changed(o, s));
  REQUIRE(changed(o, 2));
}

TEST_CASE("dt loss: the masked mean cross-entropy, padded steps change nothing", "[rc][dt]") {
  cec::core::Rng rng(3);
  std::vector<Trajectory> data{make_traj({1, 0}, rng), make_traj({0, 0, 1, 0}, rng)};
  auto algo = make_dt(tiny_dt(), 12);
  auto model = as_dt(algo).model();
  model->eval();
  torch::NoGradGuard no_grad;
  const auto batch = dt_batch(data, {0, 1}, kToyKey);
  const auto logits = model->forward(batch.steps);
  const auto loss = masked_action_loss(logits, batch.steps.actions, batch.loss_mask).item<double>();
  double sum = 0;
  int n = 0;
  for (int64_t b = 0; b < 2; ++b)
    for (int64_t t = 0; t < data[b].length(); ++t) {
      const auto l = logits[b][t].to(torch::kDouble);
      const double lse = std::log(torch::exp(l).sum().item<double>());
      sum += lse - l[data[b].actions[t].item<int64_t>()].item<double>();
      ++n;
    }
  REQUIRE(loss == Approx(sum / n).margin(1e-5));

  // Whatever the padded steps hold, the real steps' logits and the loss stay the same, and match
  // the short trajectory run alone.
  RcBatch noisy = batch;
  noisy.steps.obs[kToyKey] = batch.steps.obs.at(kToyKey).clone();
  noisy.steps.obs[kToyKey][0].slice(0, 2).fill_(2);
  noisy.steps.actions = batch.steps.actions.clone();
  noisy.steps.actions[0].slice(0, 2).fill_(2);
  noisy.steps.returns = batch.steps.returns.clone();
  noisy.steps.returns[0].slice(0, 2).fill_(-7.0f);
  const auto noisy_logits = model->forward(noisy.steps);
  REQUIRE(torch::allclose(noisy_logits[0].slice(0, 0, 2), logits[0].slice(0, 0, 2), 1e-6, 1e-6));
  REQUIRE(masked_action_loss(noisy_logits, noisy.steps.actions, noisy.loss_mask).item<double>() ==
          Approx(loss).margin(1e-6));
  const auto alone = model->forward(dt_batch(data, {0}, kToyKey).steps);
  REQUIRE(torch::allclose(alone[0], logits[0].slice(0, 0, 2), 1e-5, 1e-5));
  REQUIRE(masked_action_loss(logits, batch.steps.actions, torch::zeros({2, 4}, torch::kBool)).item<double>() == 0.0);
}

TEST_CASE("dt options and inputs: errors name the key", "[rc][dt]") {
  auto bad = [](auto edit) {
    auto o = tiny_dt();
    edit(o);
    return o;
  };
  REQUIRE_THROWS_WITH(make_dt(bad([](DtOptions& o) { o.batch_size = 0; }), 0), Catch::Contains("batch_size"));
  DtOptions read;
  REQUIRE_THROWS_WITH(cec::config::from_yaml(YAML::Load("mode: greedy\n"), read, "dt", "dt.yaml"),
                      Catch::Contains("dt.mode") && Catch::Contains("one of: release, corrected,") &&
                          Catch::Contains("greedy"));
  REQUIRE_THROWS_WITH(make_dt(bad([](DtOptions& o) { o.model.tokens = RcTokens::kAt; }), 0), Catch::Contains("model.tokens"));
  REQUIRE_THROWS_WITH(make_dt(bad([](DtOptions& o) { o.model.heads = 3; }), 0), Catch::Contains("model.heads"));
  REQUIRE_THROWS_WITH(make_dt(bad([](DtOptions& o) { o.target_return = INFINITY; }), 0),
                      Catch::Contains("target_return"));
  REQUIRE_THROWS_WITH(make_dt(bad([](DtOptions& o) { o.optim.total_steps = 0; }), 0),
                      Catch::Contains("optim.total_steps"));
  REQUIRE_THROWS_WITH(make_dt(bad([](DtOptions& o) { o.model.observations.push_back({"rgb", {3, 8, 8}, cec::core::DType::kUInt8}); }), 0),
                      Catch::Contains("model.observations"));
  REQUIRE_THROWS_AS(make_dt(bad([](DtOptions& o) { o.model.encoder = cec::models::EncoderKind::kManip; }), 0), cec::InputError);

  cec::core::Rng rng(4);
  auto algo = make_dt(tiny_dt(), 0);
  auto model = as_dt(algo).model();
  std::vector<Trajectory> data{make_traj(std::vector<float>(40, 0.f), rng)};
  const auto steps = dt_batch(data, {0}, kToyKey).steps;
  REQUIRE_THROWS_WITH(model->forward(steps), Catch::Contains("n_positions"));  // 120 tokens > 96
  auto late = dt_batch(data, {0}, kToyKey).steps;
  late = prefix(late, 4);
  late.timesteps = late.timesteps + 62;
  REQUIRE_THROWS_WITH(model->forward(late), Catch::Contains("max_ep_len"));
  auto wrong = prefix(dt_batch(data, {0}, kToyKey).steps, 4);
  wrong.obs[kToyKey] = wrong.obs[kToyKey].to(torch::kFloat);
  REQUIRE_THROWS_AS(model->forward(wrong), cec::InputError);
}

TEST_CASE("dt update: deterministic from the rng, a non-finite loss throws before any change", "[rc][dt]") {
  cec::core::Rng data_rng(5);
  std::vector<Trajectory> data{make_traj({0, 1, 0}, data_rng), make_traj({1, 0}, data_rng)};
  auto a = make_dt(tiny_dt(), 21), b = make_dt(tiny_dt(), 21);
  a->prepare(data);
  b->prepare(data);
  cec::core::Rng ra(9), rb(9);
  const auto ma = a->update(data, ra);
  const auto mb = b->update(data, rb);
  REQUIRE(ma.at("loss") == mb.at("loss"));
  REQUIRE(ma.count("acc") == 1);
  REQUIRE(ma.at("lr") == Approx(3e-3));
  auto pa = as_dt(a).model()->parameters(), pb = as_dt(b).model()->parameters();
  for (size_t i = 0; i < pa.size(); ++i) REQUIRE(torch::equal(pa[i], pb[i]));

  std::vector<Trajectory> nan_data{make_traj({0, NAN}, data_rng)};
  const auto before = pa.front().clone();
  REQUIRE_THROWS_AS(a->update(nan_data, ra), cec::Error);
  REQUIRE(torch::equal(before, as_dt(a).model()->parameters().front()));
}

TEST_CASE("dt checkpoint: round trip, the target saved, mismatches name the entry", "[rc][dt]") {
  cec::core::Rng rng(6);
  std::vector<Trajectory> data{make_traj({0, 1, 0}, rng), make_traj({2, 0.5f}, rng)};
  auto a = make_dt(tiny_dt(), 31);
  a->prepare(data);
  REQUIRE(as_dt(a).target_return() == Approx(2.5));
  cec::core::Rng r(1);
  a->update(data, r);
  std::stringstream buf;
  {
    torch::serialize::OutputArchive ar;
    a->save(ar);
    ar.save_to(buf);
  }
  auto b = make_dt(tiny_dt(), 32);
  {
    torch::serialize::InputArchive ar;
    ar.load_from(buf);
    b->load(ar);
  }
  REQUIRE(as_dt(b).target_return() == Approx(2.5));
  REQUIRE(as_dt(b).steps_done() == 1);
  auto pa = as_dt(a).model()->parameters(), pb = as_dt(b).model()->parameters();
  for (size_t i = 0; i < pa.size(); ++i) REQUIRE(torch::equal(pa[i], pb[i]));
  // The next updates agree too (optimiser state restored).
  cec::core::Rng r1(2), r2(2);
  REQUIRE(a->update(data, r1).at("loss") == b->update(data, r2).at("loss"));

  auto wider = tiny_dt();
  wider.model.width = 24;
  auto c = make_dt(wider, 0);
  buf.seekg(0);
  torch::serialize::InputArchive ar;
  ar.load_from(buf);
  REQUIRE_THROWS_WITH(c->load(ar), Catch::Contains("'model'"));
  torch::serialize::InputArchive empty;
  REQUIRE_THROWS_WITH(make_dt(tiny_dt(), 0)->load(empty), Catch::Contains("'model'"));
}

TEST_CASE("dt eval policy: release keeps R constant, corrected decrements it, equal to a full forward", "[rc][dt]") {
  cec::core::Rng rng(7);
  std::vector<Trajectory> data{make_traj({0, 1, 0}, rng), make_traj({0, 0, 3}, rng)};
  const std::vector<float> rewards{0.f, 1.f, 0.f, 0.5f};
  for (const std::string mode : {"release", "corrected"}) {
    auto o = tiny_dt();
    o.mode = *cec::core::enum_from_name<ReturnMode>(mode);
    auto algo = make_dt(o, 41);
    algo->prepare(data);
    const double target = as_dt(algo).target_return();
    REQUIRE(target == Approx(3.0));
    auto policy = algo->make_eval_policy({true, 0, ""});
    auto& dt = dynamic_cast<DtEvalPolicy&>(*policy);
    REQUIRE(dt.name() == "dt");
    auto model = as_dt(algo).model();
    model->eval();
    torch::NoGradGuard no_grad;

    const int64_t T = 4, R = 2;
    auto obs = torch::randint(0, 3, {R, T, 3, 3, 3}, torch::kByte);
    auto taken = torch::zeros({R, T}, torch::kLong);
    dt.begin(R, 0);
    for (int64_t t = 0; t < T; ++t) {
      const auto a = dt.act({{kToyKey, obs.select(1, t)}}, torch::full({R}, t == 0, torch::kBool));
      taken.select(1, t).copy_(a);
      REQUIRE(dt.cache_length(0) == (t == 0 ? 2 : 3 * t + 2));
      // The same steps as a training sequence: R constant (release) or target minus the reward
      // received so far (fixed); a_t itself does not reach logits_t.
      RcSteps s;
      s.obs[kToyKey] = obs.slice(1, 0, t + 1);
      double got = 0;
      std::vector<float> ret;
      for (int64_t k = 0; k <= t; ++k) {
        ret.push_back(static_cast<float>(mode == "release" ? target : target - got));
        got += rewards[k];
      }
      s.returns = torch::tensor(ret).view({1, t + 1}).expand({R, t + 1}).contiguous();
      s.actions = taken.slice(1, 0, t + 1).contiguous();
      s.timesteps = torch::arange(t + 1, torch::kLong).expand({R, t + 1}).contiguous();
      s.mask = torch::ones({R, t + 1}, torch::kBool);
      const auto ref = model->forward(s).select(1, t);
      REQUIRE((dt.last_logits() - ref).abs().max().item<double>() < 1e-5);
      REQUIRE(dt.last_return_token(0) == Approx(ret.back()));
      dt.observe(torch::full({R}, rewards[t]), torch::full({R}, t == T - 1, torch::kBool));
    }
    // A new episode starts with an empty cache (and, fixed, the full target again).
    dt.act({{kToyKey, obs.select(1, 0)}}, torch::ones({R}, torch::kBool));
    REQUIRE(dt.cache_length(1) == 2);
    REQUIRE(dt.last_return_token(1) == Approx(target));
    REQUIRE_THROWS_AS(dt.act({{"rgb", obs.select(1, 0)}}, torch::zeros({R}, torch::kBool)), cec::InputError);
  }
}

TEST_CASE("dt eval policy: seeded sampling per run, dropping the oldest tokens past n_positions", "[rc][dt]") {
  cec::core::Rng rng(8);
  std::vector<Trajectory> data{make_traj({0, 1}, rng)};
  auto o = tiny_dt();
  o.model.n_positions = 10;
  auto algo = make_dt(o, 51);
  algo->prepare(data);
  auto p1 = algo->make_eval_policy({false, 5, "dt-sample"});
  auto p2 = algo->make_eval_policy({false, 5, "dt-sample"});
  REQUIRE(p1->name() == "dt-sample");
  auto& d1 = dynamic_cast<DtEvalPolicy&>(*p1);
  p1->begin(3, 0);
  p2->begin(3, 0);
  for (int64_t t = 0; t < 6; ++t) {
    const auto obs = torch::randint(0, 3, {3, 3, 3, 3}, torch::kByte);
    const auto start = torch::full({3}, t == 0, torch::kBool);
    REQUIRE(torch::equal(p1->act({{kToyKey, obs}}, start), p2->act({{kToyKey, obs}}, start)));
    REQUIRE(d1.cache_length(0) == std::min<int64_t>(10, t == 0 ? 2 : 3 * t + 2));
    p1->observe(torch::zeros({3}), torch::zeros({3}, torch::kBool));
    p2->observe(torch::zeros({3}), torch::zeros({3}, torch::kBool));
  }
}

TEST_CASE("dt learns a toy task: the loss falls and the greedy policy takes the shown action", "[rc][dt]") {
  cec::core::Rng rng(9);
  std::vector<Trajectory> data;
  for (int i = 0; i < 24; ++i) data.push_back(make_traj({0, 0, 0, 0, 0, static_cast<float>(i % 2)}, rng));
  auto o = tiny_dt();
  o.model.width = 32;
  o.model.layers = 1;
  o.model.dropout = 0.1;
  auto algo = make_dt(o, 61);
  algo->prepare(data);
  cec::core::Rng train_rng(10);
  double first = 0, last = 0;
  const int steps = 120;
  for (int s = 0; s < steps; ++s) {
    const double loss = algo->update(data, train_rng).at("loss");
    if (s < 10) first += loss / 10;
    if (s >= steps - 10) last += loss / 10;
  }
  REQUIRE(last < 0.5 * first);
  REQUIRE(last < 0.3);

  auto policy = algo->make_eval_policy({true, 0, ""});
  policy->begin(4, 0);
  int right = 0, total = 0;
  for (int64_t t = 0; t < 6; ++t) {
    auto want = torch::empty({4}, torch::kLong);
    for (int64_t r = 0; r < 4; ++r) want[r] = rng.uniform_int(0, 2);
    auto obs = toy_obs(want, rng);
    const auto a = policy->act({{kToyKey, obs}}, torch::full({4}, t == 0, torch::kBool));
    right += (a == want).sum().item<int>();
    total += 4;
    policy->observe(torch::zeros({4}), torch::zeros({4}, torch::kBool));
  }
  REQUIRE(right >= total - 1);
}
