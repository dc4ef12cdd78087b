// Agentic Transformer: chains of hindsight built from hand-made trajectories with known returns
// (sorting, relabelled R, completion flags, timesteps, loss mask, levels never mixed), the chain
// sampler, the 5-token layout, the evaluation policy's context in both modes against a forward
// written token by token, and a toy task learnt.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "cec/core/yaml_bind.h"
#include "cec/baselines/rc/at.h"
#include "cec/core/error.h"
#include "rc_fixtures.h"

using namespace cec::baselines;
using namespace cec::baselines::rc;

namespace {
using cec::test::kToyKey;
using cec::test::make_traj;
using cec::test::toy_obs;

AtOptions tiny_at() {
  AtOptions o;
  o.model = cec::test::tiny_rc_model(o.model, 128, 400);
  o.batch_size = 2;
  o.optim.warmup_steps = 0;
  o.optim.lr = 3e-3;
  return o;
}

At& as_at(std::unique_ptr<Algorithm>& a) { return dynamic_cast<At&>(*a); }

torch::Tensor floats(const std::vector<float>& v) { return torch::tensor(v, torch::kFloat); }
torch::Tensor longs(const std::vector<int64_t>& v) { return torch::tensor(v, torch::kLong); }
}  // namespace

TEST_CASE("at chain: sorted by return, R* - reward so far, d at the ends, chain timesteps, loss on the best",
          "[rc][at]") {
  cec::core::Rng rng(1);
  // Returns 2, 0, 1 with lengths 2, 3, 1.
  std::vector<Trajectory> data{make_traj({1, 1}, rng), make_traj({0, 0, 0}, rng), make_traj({1}, rng)};
  ChainOptions chain;
  const auto b = at_batch(data, {{0, 1, 2}, {1, 2}}, kToyKey, chain);
  const auto& s = b.steps;
  REQUIRE(s.actions.sizes() == torch::IntArrayRef({2, 6}));
  // Chain 0 is trajectory 1 (G 0), 2 (G 1), 0 (G 2); R* = 2.
  REQUIRE(torch::equal(s.actions[0], torch::cat({data[1].actions, data[2].actions, data[0].actions})));
  REQUIRE(torch::equal(s.obs.at(kToyKey)[0], torch::cat({data[1].obs.at(kToyKey), data[2].obs.at(kToyKey), data[0].obs.at(kToyKey)})));
  REQUIRE(torch::equal(s.rewards[0], floats({0, 0, 0, 1, 1, 1})));
  REQUIRE(torch::equal(s.returns[0], floats({2, 2, 2, 2, 2, 1})));
  REQUIRE(torch::equal(s.dones[0], longs({0, 0, 0, 0, 0, 1})));
  REQUIRE(torch::equal(s.timesteps[0], torch::arange(6, torch::kLong)));
  REQUIRE(torch::equal(b.loss_mask[0], torch::tensor({false, false, false, false, true, true})));
  REQUIRE(s.mask[0].all().item<bool>());
  // Chain 1 is trajectory 1 (G 0) then 2 (G 1 = R*), padded to 6 steps.
  REQUIRE(torch::equal(s.returns[1], floats({1, 1, 1, 1, 0, 0})));
  REQUIRE(torch::equal(s.dones[1], longs({0, 0, 0, 1, 0, 0})));
  REQUIRE(torch::equal(s.mask[1], torch::tensor({true, true, true, true, false, false})));
  REQUIRE(torch::equal(b.loss_mask[1], torch::tensor({false, false, false, true, false, false})));

  chain.timesteps = ChainTimesteps::kEpisode;
  const auto e = at_batch(data, {{0, 1, 2}}, kToyKey, chain);
  REQUIRE(torch::equal(e.steps.timesteps[0], longs({0, 1, 2, 0, 0, 1})));

  // Ties keep data order (stable) and every trajectory at R* is marked complete.
  std::vector<Trajectory> tied{make_traj({1, 0}, rng), make_traj({0.5f, 0.5f, 0}, rng), make_traj({0}, rng)};
  const auto t = at_batch(tied, {{0, 1, 2}}, kToyKey, ChainOptions{});
  REQUIRE(torch::equal(t.steps.actions[0], torch::cat({tied[2].actions, tied[0].actions, tied[1].actions})));
  REQUIRE(torch::equal(t.steps.dones[0], longs({0, 0, 1, 0, 0, 1})));
  REQUIRE(torch::equal(t.steps.returns[0], floats({1, 1, 0, 1, 0.5f, 0})));
  REQUIRE(torch::equal(t.loss_mask[0], torch::tensor({false, false, false, true, true, true})));
}

TEST_CASE("at chain sampling: n consecutive trajectories of one level, n clamped to the level", "[rc][at]") {
  cec::core::Rng rng(2);
  std::vector<Trajectory> data;
  const std::vector<int64_t> level_sizes{5, 3, 1};
  for (size_t l = 0; l < level_sizes.size(); ++l)
    for (int64_t i = 0; i < level_sizes[l]; ++i) data.push_back(make_traj({0}, rng, static_cast<int64_t>(l) + 10));
  const auto levels = level_ranges(data);
  REQUIRE(levels.size() == 3);
  REQUIRE(levels[1].level == 11);
  REQUIRE(levels[1].begin == 5);
  REQUIRE(levels[1].end == 8);

  ChainOptions o;
  std::set<int64_t> seen_levels, seen_n0;
  cec::core::Rng r(3);
  for (int k = 0; k < 400; ++k) {
    const auto c = sample_chain(levels, o, r);
    REQUIRE(!c.empty());
    REQUIRE(c.size() <= 4);
    const int64_t level = data[c.front()].level;
    seen_levels.insert(level);
    for (size_t i = 0; i < c.size(); ++i) {
      REQUIRE(data[c[i]].level == level);
      if (i > 0) REQUIRE(c[i] == c[i - 1] + 1);
    }
    if (level == 12) REQUIRE(c.size() == 1);
    if (level == 11) REQUIRE(c.size() <= 3);
    if (level == 10) seen_n0.insert(static_cast<int64_t>(c.size()));
  }
  REQUIRE(seen_levels.size() == 3);
  REQUIRE(seen_n0 == std::set<int64_t>{1, 2, 3, 4});
  o.episodes_min = o.episodes_max = 2;
  cec::core::Rng r1(4), r2(4);
  const auto x = sample_at_batch(data, 3, kToyKey, o, r1);
  const auto y = sample_at_batch(data, 3, kToyKey, o, r2);
  REQUIRE(torch::equal(x.steps.actions, y.steps.actions));

  data.push_back(make_traj({0}, rng, 10));  // level 10 again after 11 and 12
  REQUIRE_THROWS_WITH(level_ranges(data), Catch::Contains("level"));
  o.episodes_max = 1;
  REQUIRE_THROWS_WITH(validate(o, "at"), Catch::Contains("episodes_max"));
}

TEST_CASE("at layout: 5 tokens per step, logits_t see R_t, s_t and (a, r, d)_{<t} only", "[rc][at]") {
  cec::core::Rng rng(5);
  // Returns 1 and 0.5: the chain is trajectory 1 then 0.
  std::vector<Trajectory> data{make_traj({0, 1, 0}, rng), make_traj({0.5f, 0}, rng)};
  auto algo = make_at(tiny_at(), 7);
  auto model = as_at(algo).model();
  model->eval();
  torch::NoGradGuard no_grad;
  const auto steps = at_batch(data, {{0, 1}}, kToyKey, ChainOptions{}).steps;
  const auto logits = model->forward(steps);
  const auto [tokens, mask] = model->step_tokens(steps);
  const auto& t = steps.timesteps;
  REQUIRE(torch::allclose(tokens.slice(1, 3, 25, 5), model->embed_rewards(steps.rewards, t)));
  REQUIRE(torch::allclose(tokens.slice(1, 4, 25, 5), model->embed_dones(steps.dones, t)));
  const auto hidden = model->transform(tokens, mask).hidden_blw;
  for (int64_t s = 0; s < 5; ++s) {
    REQUIRE(model->state_token(s) == 5 * s + 1);
    REQUIRE(torch::allclose(logits[0][s], model->action_logits(hidden[0][5 * s + 1]), 1e-6, 1e-6));
  }
  auto changed = [&](const RcSteps& other, int64_t s) {
    return !torch::allclose(model->forward(other)[0][s], logits[0][s], 1e-6, 1e-6);
  };
  RcSteps r = steps;
  r.rewards = steps.rewards.clone();
  r.rewards[0][2] += 3.0f;
  RcSteps d = steps;
  d.dones = steps.dones.clone();
  d.dones[0][2] = 1 - steps.dones[0][2].item<int64_t>();
  RcSteps g = steps;
  g.returns = steps.returns.clone();
  g.returns[0][2] -= 2.0f;
  for (int64_t s = 0; s <= 2; ++s) {
    REQUIRE_FALSE(changed(r, s));
    REQUIRE_FALSE(changed(d, s));
  }
  REQUIRE(changed(r, 3));
  REQUIRE(changed(d, 3));
  REQUIRE_FALSE(changed(g, 1));
  REQUIRE(changed(g, 2));

  // The loss counts the last trajectory's steps only.
  const auto batch = at_batch(data, {{0, 1}}, kToyKey, ChainOptions{});
  const double loss = masked_action_loss(logits, batch.steps.actions, batch.loss_mask).item<double>();
  double sum = 0;
  int n = 0;
  for (int64_t s = 0; s < 5; ++s) {
    if (!batch.loss_mask[0][s].item<bool>()) continue;
    const auto l = logits[0][s].to(torch::kDouble);
    sum += std::log(torch::exp(l).sum().item<double>()) - l[batch.steps.actions[0][s].item<int64_t>()].item<double>();
    ++n;
  }
  REQUIRE(n == 3);  // trajectory 0, the best, is last
  REQUIRE(loss == Approx(sum / n).margin(1e-5));
}

TEST_CASE("at eval release: constant R, d = 1[return so far >= R], final triple dropped, last k kept",
          "[rc][at]") {
  cec::core::Rng rng(6);
  std::vector<Trajectory> data{make_traj({0, 1}, rng), make_traj({0.5f}, rng)};
  auto o = tiny_at();
  o.eval_context_episodes = 2;
  auto algo = make_at(o, 17);
  algo->prepare(data);
  const double target = as_at(algo).target_return();
  REQUIRE(target == Approx(1.0));
  auto policy = algo->make_eval_policy({true, 0, ""});
  auto& at = dynamic_cast<AtEvalPolicy&>(*policy);
  auto model = as_at(algo).model();
  model->eval();
  torch::NoGradGuard no_grad;

  const std::vector<std::vector<float>> episodes{{0, 1, 0}, {0.5f, 0}, {0, 0, 0, 1}, {1}};
  // The release's token stream, written out: per step [a, r, d]_{t-1} (not at t = 0), R, s_t.
  std::vector<torch::Tensor> stream;
  auto t11 = [](int64_t t) { return torch::full({1, 1}, t, torch::kLong); };
  policy->begin(1, 0);
  for (size_t e = 0; e < episodes.size(); ++e) {
    const int64_t T = static_cast<int64_t>(episodes[e].size());
    double got = 0;
    int64_t prev_a = -1;
    float prev_r = 0;
    int64_t prev_d = 0;
    for (int64_t t = 0; t < T; ++t) {
      const auto obs = torch::randint(0, 3, {1, 3, 3, 3}, torch::kByte);
      const auto a = policy->act({{kToyKey, obs}}, torch::full({1}, t == 0, torch::kBool)).item<int64_t>();
      REQUIRE(at.last_return_token(0) == Approx(target));
      REQUIRE(at.last_timestep(0) == t);
      if (e < 2) {  // no episode has left the context yet: the stream is exactly what was fed
        if (t > 0) {
          stream.push_back(model->embed_actions(torch::full({1, 1}, prev_a, torch::kLong), t11(t - 1)));
          stream.push_back(model->embed_rewards(torch::full({1, 1}, prev_r), t11(t - 1)));
          stream.push_back(model->embed_dones(torch::full({1, 1}, prev_d, torch::kLong), t11(t - 1)));
        }
        stream.push_back(model->embed_returns(torch::full({1, 1}, static_cast<float>(target)), t11(t)));
        stream.push_back(model->embed_states(model->state_features({{kToyKey, obs.unsqueeze(1)}}), t11(t)));
        const auto tokens = torch::cat(stream, 1);
        REQUIRE(at.cache_length(0) == tokens.size(1));
        const auto h = model->transform(tokens, torch::ones({1, tokens.size(1)}, torch::kBool)).hidden_blw;
        REQUIRE((at.last_logits()[0] - model->action_logits(h[0][tokens.size(1) - 1])).abs().max().item<double>() <
                1e-5);
      }
      got += episodes[e][t];
      prev_a = a;
      prev_r = episodes[e][t];
      prev_d = got >= target ? 1 : 0;
      policy->observe(torch::full({1}, episodes[e][t]), torch::full({1}, t == T - 1, torch::kBool));
    }
    // 5T - 3 tokens per finished episode: its final (a, r, d) never enters the cache.
    const std::vector<std::vector<int64_t>> kept{{12}, {12, 7}, {7, 17}, {17, 2}};
    REQUIRE(at.context_episode_tokens(0) == kept[e]);
  }
  policy->act({{kToyKey, torch::zeros({1, 3, 3, 3}, torch::kByte)}}, torch::ones({1}, torch::kBool));
  REQUIRE(at.cache_length(0) == 17 + 2 + 2);
}

TEST_CASE("at eval corrected: R* - reward so far, final triples kept, chain timesteps = a training chain's forward",
          "[rc][at]") {
  cec::core::Rng rng(7);
  std::vector<Trajectory> data{make_traj({0, 1}, rng), make_traj({0.5f}, rng)};
  for (const std::string timesteps : {"chain", "episode"}) {
    auto o = tiny_at();
    o.mode = ReturnMode::kCorrected;
    o.eval_context_episodes = 2;
    o.chain.timesteps = *cec::core::enum_from_name<ChainTimesteps>(timesteps);
    auto algo = make_at(o, 19);
    algo->prepare(data);
    const double target = as_at(algo).target_return();
    auto policy = algo->make_eval_policy({true, 0, ""});
    auto& at = dynamic_cast<AtEvalPolicy&>(*policy);
    auto model = as_at(algo).model();
    model->eval();
    torch::NoGradGuard no_grad;

    const std::vector<std::vector<float>> episodes{{0, 1, 0}, {0.5f, 0}, {0, 0, 0, 1}};
    // Every step as a training chain row: obs, R, a, r, d, timestep.
    struct Step {
      torch::Tensor obs;
      float ret, reward;
      int64_t action, done, timestep;
    };
    std::vector<std::vector<Step>> played;
    policy->begin(1, 0);
    for (size_t e = 0; e < episodes.size(); ++e) {
      const int64_t T = static_cast<int64_t>(episodes[e].size());
      // The context: the last 2 finished episodes, timesteps from 0 at the oldest one (chain).
      std::vector<Step> chain;
      for (size_t k = e >= 2 ? e - 2 : 0; k < e; ++k) chain.insert(chain.end(), played[k].begin(), played[k].end());
      int64_t offset = 0;
      for (auto& s : chain) s.timestep = timesteps == "chain" ? offset++ : s.timestep;
      std::vector<Step> current;
      double got = 0;
      for (int64_t t = 0; t < T; ++t) {
        const auto obs = torch::randint(0, 3, {1, 3, 3, 3}, torch::kByte);
        const auto a = policy->act({{kToyKey, obs}}, torch::full({1}, t == 0, torch::kBool)).item<int64_t>();
        const int64_t ts = timesteps == "chain" ? offset + t : t;
        REQUIRE(at.last_return_token(0) == Approx(target - got));
        REQUIRE(at.last_timestep(0) == ts);
        current.push_back({obs[0], static_cast<float>(target - got), episodes[e][t], a, 0, ts});
        std::vector<Step> all = chain;
        all.insert(all.end(), current.begin(), current.end());
        const int64_t n = static_cast<int64_t>(all.size());
        RcSteps s;
        std::vector<torch::Tensor> obs_all;
        std::vector<float> ret, rew;
        std::vector<int64_t> act, done, tss;
        for (const auto& st : all) {
          obs_all.push_back(st.obs);
          ret.push_back(st.ret);
          rew.push_back(st.reward);
          act.push_back(st.action);
          done.push_back(st.done);
          tss.push_back(st.timestep);
        }
        s.obs[kToyKey] = torch::stack(obs_all).unsqueeze(0);
        s.returns = floats(ret).unsqueeze(0);
        s.rewards = floats(rew).unsqueeze(0);
        s.actions = longs(act).unsqueeze(0);
        s.dones = longs(done).unsqueeze(0);
        s.timesteps = longs(tss).unsqueeze(0);
        s.mask = torch::ones({1, n}, torch::kBool);
        const auto ref = model->forward(s)[0][n - 1];
        REQUIRE((at.last_logits()[0] - ref).abs().max().item<double>() < 1e-5);
        got += episodes[e][t];
        policy->observe(torch::full({1}, episodes[e][t]), torch::full({1}, t == T - 1, torch::kBool));
      }
      current.back().done = got >= target ? 1 : 0;
      played.push_back(current);
      const std::vector<std::vector<int64_t>> kept{{15}, {15, 10}, {10, 20}};
      REQUIRE(at.context_episode_tokens(0) == kept[e]);
    }
  }
}

TEST_CASE("at options: errors name the key, the Irreversible Path preset", "[rc][at]") {
  auto o = tiny_at();
  o.model.tokens = RcTokens::kDt;
  REQUIRE_THROWS_WITH(make_at(o, 0), Catch::Contains("model.tokens"));
  o = tiny_at();
  o.eval_context_episodes = -1;
  REQUIRE_THROWS_WITH(make_at(o, 0), Catch::Contains("eval_context_episodes"));
  // Modes are refused by name where the config is read, listing the accepted names.
  o = tiny_at();
  REQUIRE_THROWS_WITH(cec::config::from_yaml(YAML::Load("timesteps: global\n"), o, "at", "at.yaml"),
                      Catch::Contains("at.yaml") && Catch::Contains("at.timesteps") &&
                          Catch::Contains("one of: chain, episode") && Catch::Contains("global"));
  REQUIRE_THROWS_WITH(cec::config::from_yaml(YAML::Load("mode: hindsight\n"), o, "at", "at.yaml"),
                      Catch::Contains("at.mode") && Catch::Contains("one of: release, corrected,") &&
                          Catch::Contains("hindsight"));
  cec::config::from_yaml(YAML::Load("mode: corrected\ntimesteps: episode\n"), o, "at", "at.yaml");
  REQUIRE(o.mode == ReturnMode::kCorrected);
  // The names before the rename (original, fixed) still read, as the values they named, and are
  // written back by the new names.
  cec::config::from_yaml(YAML::Load("mode: original\n"), o, "at", "at.yaml");
  REQUIRE(o.mode == ReturnMode::kRelease);
  CHECK(cec::config::to_yaml(o)["mode"].as<std::string>() == "release");
  cec::config::from_yaml(YAML::Load("mode: fixed\n"), o, "at", "at.yaml");
  REQUIRE(o.mode == ReturnMode::kCorrected);
  CHECK(cec::config::to_yaml(o)["mode"].as<std::string>() == "corrected");
  REQUIRE(o.chain.timesteps == ChainTimesteps::kEpisode);
  const auto ip = AtOptions::irreversible_path();
  REQUIRE(ip.batch_size == 1);
  REQUIRE(ip.chain.episodes_max == 3);
  REQUIRE(ip.eval_context_episodes == 2);
  const AtOptions def;
  REQUIRE(def.model.max_ep_len == 2400);
  REQUIRE(def.model.n_positions == 12000);
  REQUIRE(def.model.tokens == RcTokens::kAt);
  REQUIRE(std::isnan(def.target_return));
}

TEST_CASE("at learns a toy task: the loss falls and the greedy policy takes the shown action", "[rc][at]") {
  cec::core::Rng rng(8);
  std::vector<Trajectory> data;
  for (int level = 0; level < 2; ++level)
    for (int i = 0; i < 12; ++i) data.push_back(make_traj({0, 0, 0, static_cast<float>(i % 3 == 0)}, rng, level));
  auto o = tiny_at();
  o.model.width = 32;
  o.model.layers = 1;
  o.model.dropout = 0.1;
  o.batch_size = 4;
  auto algo = make_at(o, 23);
  algo->prepare(data);
  cec::core::Rng train_rng(9);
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
  policy->begin(2, 0);
  int right = 0, total = 0;
  for (int e = 0; e < 3; ++e)
    for (int64_t t = 0; t < 4; ++t) {
      auto want = torch::empty({2}, torch::kLong);
      for (int64_t r = 0; r < 2; ++r) want[r] = rng.uniform_int(0, 2);
      const auto a = policy->act({{kToyKey, toy_obs(want, rng)}}, torch::full({2}, t == 0, torch::kBool));
      right += (a == want).sum().item<int>();
      total += 2;
      policy->observe(torch::full({2}, t == 3 ? 1.0f : 0.0f), torch::full({2}, t == 3, torch::kBool));
    }
  REQUIRE(right >= total - 1);
}
