// CecPolicy: both presets run on a tiny batch, the masked NLL matches a hand reduction and falls
// under a few optimiser steps on a fixed batch; chunking carries the memory; inputs are checked.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <cmath>

#include "cec/core/error.h"
#include "models/cec_policy.h"
#include "models/script_writer.h"
#include "script_parity.h"

using namespace cec::models;

namespace {
ObsMap random_obs(const CecPolicyOptions& o, int64_t B, int64_t T) {
  ObsMap obs;
  for (const auto& k : o.observations()) {
    std::vector<int64_t> shape{B, T};
    shape.insert(shape.end(), k.shape.begin(), k.shape.end());
    obs[k.key] = k.dtype == cec::core::DType::kUInt8 ? torch::randint(0, 256, shape, torch::kUInt8) : torch::randn(shape);
  }
  return obs;
}

torch::Tensor first_flags(int64_t B, int64_t T) {
  auto f = torch::zeros({B, T}, torch::kBool);
  f.select(1, 0).fill_(true);
  return f;
}

// Adam steps on one fixed batch; returns the NLL before the first and after the last step.
std::pair<double, double> fit(CecPolicy& policy, const ObsMap& obs, const torch::Tensor& prev,
                              const torch::Tensor& first, const torch::Tensor& actions, const torch::Tensor& mask,
                              int steps, uint64_t crop_seed) {
  torch::optim::Adam opt(policy->parameters(), torch::optim::AdamOptions(1e-3));
  double before = 0, after = 0;
  for (int i = 0; i <= steps; ++i) {
    cec::core::Rng rng(crop_seed);  // the same crops every step: a fixed batch
    auto out = policy->forward(obs, prev, first, policy->initial_state(first.size(0)), &rng);
    auto loss = policy->nll_sum(out.params, actions, mask) / mask.sum().item<double>();
    REQUIRE(std::isfinite(loss.item<double>()));
    if (i == 0) before = loss.item<double>();
    if (i == steps) {
      after = loss.item<double>();
      break;
    }
    opt.zero_grad();
    loss.backward();
    opt.step();
  }
  return {before, after};
}
}  // namespace

TEST_CASE("maze preset: forward shapes, masked nll, nll falls on a fixed batch") {
  torch::manual_seed(0);
  const auto o = CecPolicyOptions::maze();
  REQUIRE(o.txl().hidden() == 256);
  REQUIRE(o.txl().context_len() == 500);
  REQUIRE(o.txl().memory_size() == 1000);
  CecPolicy policy(o);
  REQUIRE(policy->feature_dim() == 256 + 16);
  REQUIRE(policy->action_spec().discrete);
  REQUIRE(policy->action_spec().n_actions == 7);
  REQUIRE(policy->observation_spec().size() == 1);
  REQUIRE(policy->observation_spec()[0].key == "rgb");

  const int64_t B = 2, T = 4;
  const auto obs = random_obs(o, B, T);
  const auto prev = torch::randint(-1, 7, {B, T}, torch::kLong);
  const auto first = first_flags(B, T);
  const auto actions = torch::randint(0, 7, {B, T}, torch::kLong);
  auto mask = torch::ones({B, T}, torch::kBool);
  mask[1][3] = false;

  auto out = policy->forward(obs, prev, first, policy->initial_state(B));
  REQUIRE(out.params.logits_na.sizes() == torch::IntArrayRef({B, T, 7}));
  REQUIRE(out.state.batch() == B);
  const auto lp = policy->log_prob(out.params, actions);
  const double manual = -(lp.sum() - lp[1][3]).item<double>();
  REQUIRE(policy->nll_sum(out.params, actions, mask).item<double>() == Approx(manual).epsilon(1e-6));

  const auto [before, after] = fit(policy, obs, prev, first, actions, mask, 6, 0);
  REQUIRE(after < before - 0.05);
}

TEST_CASE("manip preset: forward shapes, nll falls on a fixed batch") {
  torch::manual_seed(1);
  const auto o = CecPolicyOptions::manip();
  REQUIRE(o.txl().hidden() == 400);
  REQUIRE(o.txl().layers() == 2);
  REQUIRE(o.txl().context_len() == 200);
  REQUIRE(o.txl().memory_size() == 400);
  CecPolicy policy(o);
  REQUIRE(policy->feature_dim() == 64 + 64 + 9);
  REQUIRE(!policy->action_spec().discrete);
  REQUIRE(policy->action_spec().action_dim == 7);
  REQUIRE(policy->observation_spec().size() == 5);

  const int64_t B = 1, T = 3;
  const auto obs = random_obs(o, B, T);
  const auto first = first_flags(B, T);
  const auto actions = torch::rand({B, T, 7}) * 2 - 1;
  const auto mask = torch::ones({B, T}, torch::kBool);
  policy->train();
  REQUIRE_THROWS_WITH(policy->forward(obs, {}, first, policy->initial_state(B)), Catch::Contains("generator"));
  cec::core::Rng rng(3);
  auto out = policy->forward(obs, {}, first, policy->initial_state(B), &rng);
  REQUIRE(out.params.means_nka.sizes() == torch::IntArrayRef({B, T, 5, 7}));
  REQUIRE(out.params.mix_logits_nk.sizes() == torch::IntArrayRef({B, T, 5}));

  const auto [before, after] = fit(policy, obs, {}, first, actions, mask, 5, 3);
  REQUIRE(after < before);
}

TEST_CASE("policy chunks carry the memory between calls and first wipes it") {
  torch::manual_seed(2);
  auto o = CecPolicyOptions::maze();
  o.impala().channels({4, 8}).out_dim(32);
  o.txl().hidden(32).layers(2).heads(4).context_len(3).memory_size(6);
  o.categorical().hidden(16);
  CecPolicy policy(o);
  policy->eval();
  const int64_t B = 2, T = 6;
  const auto obs = random_obs(o, B, T);
  const auto prev = torch::randint(-1, 7, {B, T}, torch::kLong);
  const auto first = first_flags(B, T);
  // The second chunk after the first one's memory differs from the same chunk on a fresh state.
  auto s0 = policy->initial_state(B);
  ObsMap a, b;
  for (const auto& [k, v] : obs) {
    a[k] = v.narrow(1, 0, 3);
    b[k] = v.narrow(1, 3, 3);
  }
  auto out_a = policy->forward(a, prev.narrow(1, 0, 3), first.narrow(1, 0, 3), s0);
  auto out_b = policy->forward(b, prev.narrow(1, 3, 3), first.narrow(1, 3, 3), out_a.state);
  auto fresh_b = policy->forward(b, prev.narrow(1, 3, 3), first.narrow(1, 3, 3), s0);
  REQUIRE(!torch::allclose(out_b.params.logits_na, fresh_b.params.logits_na, 1e-6, 1e-7));
  // A `first` flag at the chunk start wipes the memory: then the carried state does not matter.
  auto wipe = first.narrow(1, 3, 3).clone();
  wipe.select(1, 0).fill_(true);
  auto wiped_b = policy->forward(b, prev.narrow(1, 3, 3), wipe, out_a.state);
  auto fresh_wiped_b = policy->forward(b, prev.narrow(1, 3, 3), wipe, s0);
  REQUIRE(torch::allclose(wiped_b.params.logits_na, fresh_wiped_b.params.logits_na, 1e-5, 1e-6));
}

TEST_CASE("policy act runs one evaluation step per call for B runs") {
  torch::manual_seed(4);
  auto o = CecPolicyOptions::maze();
  o.impala().channels({4}).out_dim(16);
  o.txl().hidden(32).layers(1).heads(4).context_len(4).memory_size(8);
  CecPolicy policy(o);
  policy->eval();
  auto state = policy->initial_state(3);
  auto prev = torch::full({3}, -1, torch::kLong);
  cec::core::Rng rng(1);
  for (int t = 0; t < 5; ++t) {
    ObsMap obs{{"rgb", torch::randint(0, 256, {3, 3, 72, 96}, torch::kUInt8)}};
    const auto first = torch::full({3}, t == 0, torch::kBool);
    const auto a = policy->act(obs, prev, first, state, /*deterministic=*/t % 2 == 0, &rng);
    REQUIRE(a.sizes() == torch::IntArrayRef({3}));
    REQUIRE(a.scalar_type() == torch::kLong);
    REQUIRE(((a >= 0) & (a < 7)).all().item<bool>());
    prev = a;
  }
  auto m = CecPolicyOptions::manip();
  m.txl().hidden(16).layers(1).heads(2).context_len(2).memory_size(4);
  m.gmm().hidden(8);
  CecPolicy manip(m);
  manip->eval();
  auto ms = manip->initial_state(1);
  ObsMap mobs;
  for (const auto& k : m.observations()) {
    std::vector<int64_t> shape{1};
    shape.insert(shape.end(), k.shape.begin(), k.shape.end());
    mobs[k.key] = k.dtype == cec::core::DType::kUInt8 ? torch::zeros(shape, torch::kUInt8) : torch::zeros(shape);
  }
  REQUIRE_THROWS(manip->act(mobs, {}, torch::ones({1}, torch::kBool), ms, true, nullptr));
  const auto act = manip->act(mobs, {}, torch::ones({1}, torch::kBool), ms, true, &rng);
  REQUIRE(act.sizes() == torch::IntArrayRef({1, 7}));
  REQUIRE(act.abs().max().item<double>() <= 1.0 + 1e-3);
}

TEST_CASE("policy rejects bad options and bad inputs naming the key") {
  // Unknown encoder and head names are errors where the config is read (test_yaml_bind).
  auto g = CecPolicyOptions::manip();
  g.use_prev_action(true);
  REQUIRE_THROWS_WITH(CecPolicy(g), Catch::Contains("use_prev_action"));
  auto bad_dtype = CecPolicyOptions::maze();
  bad_dtype.observations()[0].dtype = cec::core::DType::kInt16;
  REQUIRE_THROWS_WITH(CecPolicy(bad_dtype), Catch::Contains("observations['rgb'].dtype"));

  auto small = CecPolicyOptions::maze();
  small.impala().channels({4}).out_dim(8);
  small.txl().hidden(16).layers(1).heads(2).context_len(2).memory_size(4);
  CecPolicy policy(small);
  const auto first = first_flags(1, 2);
  const auto prev = torch::full({1, 2}, -1, torch::kLong);
  ObsMap none;
  REQUIRE_THROWS_WITH(policy->forward(none, prev, first, policy->initial_state(1)), Catch::Contains("obs['rgb']"));
  ObsMap wrong{{"rgb", torch::zeros({1, 2, 3, 72, 96}, torch::kFloat)}};
  REQUIRE_THROWS_WITH(policy->forward(wrong, prev, first, policy->initial_state(1)),
                      Catch::Contains("obs['rgb']") && Catch::Contains("uint8"));
  ObsMap shape{{"rgb", torch::zeros({1, 2, 3, 72, 95}, torch::kUInt8)}};
  REQUIRE_THROWS_AS(policy->forward(shape, prev, first, policy->initial_state(1)), cec::InputError);
  ObsMap good{{"rgb", torch::zeros({1, 2, 3, 72, 96}, torch::kUInt8)}};
  REQUIRE_THROWS_WITH(policy->forward(good, torch::Tensor(), first, policy->initial_state(1)),
                      Catch::Contains("prev_actions"));
}

TEST_CASE("policy step (evaluation path) gives the chunk forward's distribution") {
  torch::manual_seed(6);
  auto o = CecPolicyOptions::maze();
  o.impala().channels({4, 8}).out_dim(32);
  o.txl().hidden(32).layers(2).heads(4).context_len(6).memory_size(12);
  o.categorical().hidden(16).last_layer_gain(1.0);  // logits of order 1, not 0.01
  CecPolicy policy(o);
  policy->eval();
  const int64_t B = 2, T = 6;
  const auto obs = random_obs(o, B, T);
  const auto prev = torch::randint(-1, 7, {B, T}, torch::kLong);
  auto first = first_flags(B, T);
  first[1][3] = true;  // row 1 restarts mid-sequence
  torch::Tensor logits_btn;
  {
    torch::NoGradGuard g;
    logits_btn = policy->forward(obs, prev, first, policy->initial_state(B)).params.logits_na;
  }
  auto state = policy->initial_state(B);
  for (int64_t t = 0; t < T; ++t) {
    ObsMap obs_b;
    for (const auto& [k, v] : obs) obs_b[k] = v.select(1, t);
    const auto p = policy->step(obs_b, prev.select(1, t), first.select(1, t), state);
    // The fast path uses fp16 weight copies (models/transformer_xl.h): agreement to ~1e-2.
    REQUIRE(torch::allclose(p.logits_na, logits_btn.select(1, t), 2e-2, 2e-2));
  }
  // The tolerance discriminates: step 2 on an empty memory (attending to itself only) lands
  // outside it.
  ObsMap obs_2;
  for (const auto& [k, v] : obs) obs_2[k] = v.select(1, 2);
  auto fresh = policy->initial_state(B);
  const auto q = policy->step(obs_2, prev.select(1, 2), torch::zeros({B}, torch::kBool), fresh);
  REQUIRE((q.logits_na - logits_btn.select(1, 2)).abs().max().item<double>() > 0.1);
}

TEST_CASE("cec policy: the TorchScript twin equals step() and most_likely_action()", "[export]") {
  // Sizes where the native step is fp32 too (no fp16 kernels), logits spread so argmaxes do not tie.
  auto small = [](CecPolicyOptions o) {
    o.txl().hidden(20).layers(2).heads(4).pointwise_ratio(3).context_len(8).memory_size(40).n_rel_basis(5);
    o.categorical().hidden(16).last_layer_gain(1.0);
    o.gmm().hidden(16).modes(3).mean_last_layer_gain(1.0);
    return o;
  };
  CecPolicyOptions impala = small(CecPolicyOptions::maze());
  impala.observations({{"rgb", {3, 20, 24}, cec::core::DType::kUInt8}}).impala().channels({4, 8}).out_dim(24);
  CecPolicyOptions symbolic = small(CecPolicyOptions::maze());
  symbolic.observations({{"symbolic", {4, 9, 9}, cec::core::DType::kUInt8}}).encoder(cec::models::EncoderKind::kSymbolic).use_prev_action(false);
  symbolic.symbolic().channels({8, 8}).out_dim(24);
  CecPolicyOptions manip = small(CecPolicyOptions::manip());
  manip.observations({{"agentview_image", {3, 24, 24}, cec::core::DType::kUInt8},
                      {"robot0_eye_in_hand_image", {3, 24, 24}, cec::core::DType::kUInt8},
                      {"robot0_eef_pos", {3}, cec::core::DType::kFloat32},
                      {"robot0_gripper_qpos", {2}, cec::core::DType::kFloat32}});
  manip.camera().crop_height(20).crop_width(20).feature_dim(16).spatial_softmax().keypoints(8);
  manip.camera().resnet().norm("group");
  const std::pair<const char*, CecPolicyOptions> cases[] = {{"impala", impala}, {"symbolic", symbolic}, {"manip", manip}};
  for (const auto& [name, o] : cases) {
    torch::manual_seed(11);
    CecPolicy policy(o);
    policy->eval();
    script::Writer W(*policy);
    cec_policy_script(W, o);
    W.line(0, "def step(self, obs: Dict[str, Tensor], prev_action: Optional[Tensor], first: Tensor, state: Dict[str, Tensor]) -> Tuple[Dict[str, Tensor], Dict[str, Tensor]]:");
    W.line(1, "y, new_state = self._transformer(self._encode(obs, prev_action), first, state, False)");
    W.line(1, "return self._head(y), new_state");
    auto m = cec::models_test::compile_script(*policy, "", W.str());
    const bool categorical = o.head() == cec::models::HeadKind::kCategorical;
    for (int64_t B : {1, 3}) {
      PolicyState native = policy->initial_state(B);
      c10::Dict<std::string, torch::Tensor> empty;
      for (size_t l = 0; l < native.txl.k_bmd.size(); ++l) {
        empty.insert("k_" + std::to_string(l), torch::zeros_like(native.txl.k_bmd[l]));
        empty.insert("v_" + std::to_string(l), torch::zeros_like(native.txl.v_bmd[l]));
      }
      empty.insert("valid", torch::zeros_like(native.txl.valid_bm));
      empty.insert("offset", torch::zeros({}, torch::kInt64));
      c10::IValue state = empty;
      std::vector<torch::Tensor> out_native, out_script, act_native, act_script;
      for (int64_t t = 0; t < 6; ++t) {
        ObsMap obs;
        c10::Dict<std::string, torch::Tensor> obs_dict;
        for (const auto& k : o.observations()) {
          std::vector<int64_t> shape{B};
          shape.insert(shape.end(), k.shape.begin(), k.shape.end());
          obs[k.key] = k.dtype == cec::core::DType::kUInt8 ? torch::randint(0, 256, shape, torch::kUInt8) : torch::randn(shape);
          obs_dict.insert(k.key, obs[k.key]);
        }
        const auto prev = torch::randint(-1, o.categorical().n_actions(), {B}, torch::kInt64);
        const auto first = torch::full({B}, t == 0, torch::kBool);
        const HeadParams p = policy->step(obs, o.use_prev_action() ? prev : torch::Tensor(), first, native);
        const auto out = m.run_method("step", obs_dict, o.use_prev_action() ? c10::IValue(prev) : c10::IValue(), first, state)
                             .toTuple();
        state = out->elements()[1];
        const auto params = out->elements()[0].toGenericDict();
        out_native.push_back(categorical ? p.logits_na : p.means_nka.flatten(1));
        out_script.push_back(params.at(categorical ? "logits" : "means").toTensor().flatten(1));
        act_native.push_back(policy->most_likely_action(p));
        act_script.push_back(m.run_method("action_of", out->elements()[0]).toTensor());
      }
      const std::string what = std::string("cec_policy/") + name;
      cec::models_test::check_parity(what + (categorical ? "/logits" : "/means"), torch::stack(out_native),
                                     torch::stack(out_script));
      cec::models_test::check_parity(what + "/action", torch::stack(act_native), torch::stack(act_script));
    }
  }
}
