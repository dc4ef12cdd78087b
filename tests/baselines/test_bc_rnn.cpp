// BC-RNN: the evaluation resets the LSTM state at every episode start and every seq_len steps of
// an episode (compared with a fresh policy fed the same observations), a training window from a
// zero state is the evaluation's first seq_len steps, the method imitates a deterministic
// demonstrator, gmm_mode takes the most likely mode's mean, and checkpoints restore it exactly.
#include <catch2/catch.hpp>

#include <sstream>

#include "cec/baselines/robomimic/bc_rnn.h"
#include "cec/core/error.h"

using namespace cec::baselines;
using namespace cec::baselines::robomimic;

namespace {

// One mode and a zero evaluation scale: the low-noise action is exactly the mode's mean, so two
// policies can be compared action for action whatever their generators drew.
BcRnnOptions tiny_bc_rnn() {
  BcRnnOptions o;
  o.observations = {{"x", {3}, cec::core::DType::kFloat32}};
  o.action_dim = 2;
  o.rnn_hidden = 16;
  o.gmm_modes = 1;
  o.eval_scale = 0.0;
  o.batch = 8;
  return o;
}

torch::Tensor random_obs(int64_t n, int64_t dim, uint64_t seed) {
  cec::core::Rng rng(seed);
  return torch::randn({n, dim}, torch_generator(rng));
}

torch::Tensor act1(cec::eval::EvalPolicy& p, const torch::Tensor& obs, bool start) {
  return p.act({{"x", obs.unsqueeze(0)}}, torch::full({1}, start, torch::kBool));
}

}  // namespace

TEST_CASE("bc_rnn evaluation resets the LSTM state at episode start and every seq_len steps", "[robomimic][bc_rnn]") {
  BcRnn algo(tiny_bc_rnn(), 1);
  const auto obs = random_obs(16, 3, 2);
  auto run = algo.make_eval_policy({});
  run->begin(1, 0);
  std::vector<torch::Tensor> a;
  for (int64_t t = 0; t < 14; ++t) a.push_back(act1(*run, obs[t], t == 0));

  // Step 10 of the episode starts a fresh window: a fresh policy given o_10 (then o_11) agrees.
  auto fresh = algo.make_eval_policy({});
  fresh->begin(1, 0);
  CHECK(torch::equal(act1(*fresh, obs[10], true), a[10]));
  CHECK(torch::equal(act1(*fresh, obs[11], false), a[11]));
  // Inside a window the state matters: o_9 alone does not give step 9's action.
  fresh->begin(1, 0);
  CHECK_FALSE(torch::allclose(act1(*fresh, obs[9], true), a[9], 1e-6, 1e-6));

  // A new episode mid-window resets too, and restarts the 10-step count.
  const auto at_start = act1(*run, obs[14], true);
  fresh->begin(1, 0);
  CHECK(torch::equal(act1(*fresh, obs[14], true), at_start));
  for (int64_t t = 1; t < 10; ++t) act1(*run, obs[t], false);
  CHECK(torch::equal(act1(*run, obs[15], false), act1(*fresh, obs[15], true)));
}

TEST_CASE("bc_rnn runs of a batch keep their own episode step counters", "[robomimic][bc_rnn]") {
  BcRnn algo(tiny_bc_rnn(), 3);
  const auto obs0 = random_obs(12, 3, 4), obs1 = random_obs(12, 3, 5);
  auto batched = algo.make_eval_policy({});
  batched->begin(2, 0);
  torch::Tensor last;
  for (int64_t t = 0; t < 11; ++t) {
    // Run 1 starts a second episode at step 1: its window resets at steps 1 and 11, run 0's at 10.
    const auto start = torch::tensor({t == 0, t == 0 || t == 1});
    last = batched->act({{"x", torch::stack({obs0[t], obs1[t]})}}, start);
    if (t == 10) {
      auto fresh = algo.make_eval_policy({});
      fresh->begin(1, 0);
      CHECK(torch::allclose(last[0].unsqueeze(0), act1(*fresh, obs0[10], true), 1e-6, 1e-6));
    }
  }
  auto fresh = algo.make_eval_policy({});
  fresh->begin(1, 0);
  CHECK_FALSE(torch::allclose(last[1].unsqueeze(0), act1(*fresh, obs1[10], true), 1e-6, 1e-6));
  last = batched->act({{"x", torch::stack({obs0[11], obs1[11]})}}, torch::tensor({false, false}));
  CHECK(torch::allclose(last[1].unsqueeze(0), act1(*fresh, obs1[11], true), 1e-6, 1e-6));
}

TEST_CASE("a training window from a zero state is the evaluation's first seq_len steps", "[robomimic][bc_rnn]") {
  BcRnn algo(tiny_bc_rnn(), 5);
  const auto obs = random_obs(10, 3, 6);
  algo.net()->eval();
  torch::NoGradGuard no_grad;
  const auto [params, state] = algo.net()->forward({{"x", obs.unsqueeze(0)}}, LstmState{}, nullptr);
  auto policy = algo.make_eval_policy({});
  policy->begin(1, 0);
  for (int64_t t = 0; t < 10; ++t)
    CHECK(torch::allclose(act1(*policy, obs[t], t == 0)[0], params.means_nka[0][t][0], 1e-6, 1e-6));
}

TEST_CASE("bc_rnn imitates a deterministic demonstrator", "[robomimic][bc_rnn]") {
  // Demonstrator a = (0.8 x_0, -0.5 x_1) on random observations.
  auto demonstrator = [](const torch::Tensor& x) {
    return torch::stack({0.8 * x.select(-1, 0), -0.5 * x.select(-1, 1)}, -1);
  };
  std::vector<Trajectory> data;
  for (int d = 0; d < 8; ++d) {
    Trajectory t;
    t.obs["x"] = random_obs(30, 3, 100 + d).clamp(-1, 1);
    t.actions = demonstrator(t.obs["x"]);
    data.push_back(t);
  }
  auto o = tiny_bc_rnn();
  o.rnn_hidden = 32;
  o.gmm_modes = 5;
  o.eval_scale = 1e-4;
  o.lr = 5e-3;
  o.batch = 16;
  BcRnn algo(o, 7);
  algo.prepare(data);
  cec::core::Rng rng(8);
  double first = 0, last = 0;
  for (int step = 0; step < 150; ++step) {
    const double l = algo.update(data, rng).at("loss");
    if (step < 20) first += l / 20;
    if (step >= 130) last += l / 20;
  }
  CHECK(last < first - 2.0);

  const auto obs = random_obs(20, 3, 999).clamp(-1, 1);
  auto policy = algo.make_eval_policy({true, 0, "bc_rnn"});
  policy->begin(1, 0);
  double err = 0;
  for (int64_t t = 0; t < 20; ++t)
    err += (act1(*policy, obs[t], t == 0)[0] - demonstrator(obs[t])).abs().mean().item<double>() / 20;
  CHECK(err < 0.1);
}

TEST_CASE("bc_rnn checkpoints restore the network and fail naming a missing or mismatched entry",
          "[robomimic][bc_rnn]") {
  std::vector<Trajectory> data(1);
  data[0].obs["x"] = random_obs(12, 3, 1);
  data[0].actions = torch::zeros({12, 2});
  BcRnn a(tiny_bc_rnn(), 1), b(tiny_bc_rnn(), 2);
  cec::core::Rng rng(1);
  a.update(data, rng);
  torch::serialize::OutputArchive out;
  a.save(out);
  std::stringstream ss;
  out.save_to(ss);
  torch::serialize::InputArchive in;
  in.load_from(ss);
  b.load(in);
  const auto obs = random_obs(1, 3, 9);
  auto pa = a.make_eval_policy({}), pb = b.make_eval_policy({});
  pa->begin(1, 0);
  pb->begin(1, 0);
  CHECK(torch::equal(act1(*pa, obs[0], true), act1(*pb, obs[0], true)));

  torch::serialize::OutputArchive empty;
  std::stringstream es;
  empty.save_to(es);
  torch::serialize::InputArchive ein;
  ein.load_from(es);
  CHECK_THROWS_WITH(b.load(ein), Catch::Contains("'net'"));

  auto wide = tiny_bc_rnn();
  wide.rnn_hidden = 24;
  BcRnn c(wide, 1);
  std::stringstream again;
  out.save_to(again);
  torch::serialize::InputArchive in2;
  in2.load_from(again);
  CHECK_THROWS_AS(c.load(in2), cec::Error);

  auto bad = tiny_bc_rnn();
  bad.rnn_hidden = 0;
  CHECK_THROWS_WITH(make_bc_rnn(bad, 0), Catch::Contains("rnn_hidden"));
}

TEST_CASE("bc_rnn gmm_mode acts with the most likely mode's mean, without noise", "[robomimic][bc_rnn]") {
  BcRnnOptions o = tiny_bc_rnn();
  o.gmm_modes = 3;
  o.eval_scale = 0.5;  // low-noise sampling would be visibly noisy; the mode's mean is not
  BcRnn algo(o, 7);
  const auto obs = random_obs(4, 3, 8);
  algo.net()->eval();
  torch::NoGradGuard no_grad;
  const auto [params, state] = algo.net()->forward({{"x", obs.unsqueeze(0)}}, LstmState{}, nullptr);
  EvalSettings settings;
  settings.gmm_mode = true;
  auto policy = algo.make_eval_policy(settings);
  policy->begin(1, 0);
  for (int64_t t = 0; t < 4; ++t) {
    const int64_t k = params.mix_logits_nk[0][t].argmax().item<int64_t>();
    CHECK(torch::allclose(act1(*policy, obs[t], t == 0)[0], params.means_nka[0][t][k], 1e-6, 1e-6));
  }
}
