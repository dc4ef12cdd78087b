// TorchScript export of the baselines (cec/baselines/baseline_export.h, docs/export.md
// "Baselines"): per method, the exported module and the native evaluation policy (the one `cec
// eval` runs, make_eval_policy with greedy settings) side by side on random inputs, batch > 1,
// with episodes ending at random times in each row, run restarts, the DT/AT token limit
// (n_positions) reached, BC-RNN past its 10-step reset; the archive round trip, the metadata, the
// input errors, and a Python torch.jit.load cross-check.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cec/baselines/baseline_export.h"
#include "cec/baselines/rc/at.h"
#include "cec/baselines/rc/dt.h"
#include "cec/baselines/robomimic/bc_rnn.h"
#include "cec/baselines/robomimic/bcq.h"
#include "cec/baselines/robomimic/cql.h"
#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/rng.h"
#include "cec/export/policy_export.h"
#include "test_paths.h"
#include "python_torch.h"
#include "skip.h"

using namespace cec;
using namespace cec::baselines;
namespace fs = std::filesystem;

namespace {

rc::RcModelOptions tiny_rc(const std::string& tokens) {
  rc::RcModelOptions o = tokens == "at" ? rc::RcModelOptions::at() : rc::RcModelOptions::dt();
  o.observations = {cec::core::ObsSpec{"sym", {3, 3, 3}, cec::core::DType::kUInt8}};
  o.encoder = cec::models::EncoderKind::kSymbolic;
  o.symbolic.view(cec::models::PlaneView::kRaw).channels({4});
  o.n_actions = 4;
  o.width = 16;
  o.layers = 2;
  o.heads = 2;
  o.dropout = 0.0;
  o.max_ep_len = 9;  // episodes run past it: the timestep is clamped
  return o;
}

std::unique_ptr<Algorithm> tiny_dt(const std::string& mode, int64_t n_positions) {
  rc::DtOptions o;
  o.model = tiny_rc("dt");
  o.model.n_positions = n_positions;
  o.mode = *core::enum_from_name<rc::ReturnMode>(mode);
  o.target_return = 2.5;
  return rc::make_dt(o, 11);
}

std::unique_ptr<Algorithm> tiny_at(int64_t n_positions, int64_t context) {
  rc::AtOptions o;
  o.model = tiny_rc("at");
  o.model.n_positions = n_positions;
  o.target_return = 1.5;  // reached within some episodes: d flips to 1
  o.eval_context_episodes = context;
  return rc::make_at(o, 12);
}

// Larger read-out weights: the random model's logits are ~0.01 apart, far above the export's
// ~1e-6 difference, so that argmax ties do not make the two runs diverge.
void sharpen(rc::RcAlgorithm& a) {
  torch::NoGradGuard no_grad;
  for (auto& p : a.model()->named_parameters())
    if (p.key().rfind("predict_action", 0) == 0) p.value().mul_(200.0);
}

std::vector<cec::core::ObsSpec> low_dim_keys() {
  return {{"a_pos", {3}, cec::core::DType::kFloat32}, {"b_obj", {4}, cec::core::DType::kFloat32}};
}

std::map<std::string, torch::Tensor> random_obs(const std::vector<cec::core::ObsSpec>& spec, int64_t B, core::Rng& rng) {
  std::map<std::string, torch::Tensor> obs;
  auto gen = torch_generator(rng);
  for (const auto& k : spec) {
    std::vector<int64_t> shape{B};
    shape.insert(shape.end(), k.shape.begin(), k.shape.end());
    obs[k.key] = k.dtype == cec::core::DType::kUInt8 ? torch::randint(0, 3, shape, gen, torch::kUInt8) : torch::randn(shape, gen);
  }
  // An extra key the policies must ignore.
  obs["unused"] = torch::zeros({B, 2});
  return obs;
}

struct Compared {
  double param_diff = 0;   // logits (DT/AT) or distribution parameters
  double action_diff = 0;  // continuous actions; discrete: count of unequal actions
  int64_t episode_starts = 0;
  int64_t steps = 0;
  double action_max = 0;      // largest |action| (continuous): the actions are not trivial
  int64_t max_cache = 0;      // DT/AT: the most tokens a native run's cache held
};

// Runs `steps` steps of batch B: episodes end at random (p_done), rewards in {0, 0.5, 1}, the whole
// run restarts (native begin(), exported `first`) at step `restart`.
Compared side_by_side(Algorithm& alg, int64_t B, int64_t steps, double p_done, int64_t restart, uint64_t seed,
                      int64_t min_episode_len = 1) {
  torch::NoGradGuard no_grad;
  auto module = export_baseline(alg);
  const auto script = baseline_script(alg);
  auto native = alg.make_eval_policy(export_eval_settings(seed));
  core::Rng rng(seed);
  native->begin(B, 0);
  auto noise_rngs = eval::run_rngs(seed, B, 0);
  c10::IValue state = module.run_method("initial_state", B);
  auto start = torch::ones({B}, torch::kBool), first = torch::ones({B}, torch::kBool);
  auto reward = torch::zeros({B});
  std::vector<int64_t> length(B, 0);
  Compared c;
  for (int64_t t = 0; t < steps; ++t) {
    if (t == restart) {
      native->begin(B, 0);
      noise_rngs = eval::run_rngs(seed, B, 0);
      first.fill_(true);
      start.fill_(true);
    }
    c.episode_starts += start.sum().item<int64_t>();
    const auto obs = random_obs(script.observations, B, rng);
    c10::Dict<std::string, torch::Tensor> obs_d;
    for (const auto& [k, v] : obs) obs_d.insert(k, v);
    const auto native_action = native->act(obs, start);
    torch::Tensor action;
    if (script.method == "bcq") {
      const auto noise = robomimic::bcq_eval_latents(noise_rngs, script.noise_shape[0], script.noise_shape[1]);
      auto out = module.run_method("forward_noise", obs_d, reward, start, first, state, noise).toTuple();
      action = out->elements()[0].toTensor();
      state = out->elements()[1];
    } else {
      auto out = module.run_method("distribution", obs_d, reward, start, first, state).toTuple();
      const auto params = out->elements()[0].toGenericDict();
      action = module.run_method("action_of", params).toTensor();
      state = out->elements()[1];
      torch::Tensor native_logits;
      if (auto* dt = dynamic_cast<rc::DtEvalPolicy*>(native.get())) native_logits = dt->last_logits();
      if (auto* at = dynamic_cast<rc::AtEvalPolicy*>(native.get())) native_logits = at->last_logits();
      if (native_logits.defined())
        c.param_diff = std::max(c.param_diff, (params.at("logits").toTensor() - native_logits).abs().max().item<double>());
    }
    if (script.action.discrete) c.action_diff += (action != native_action).sum().item<double>();
    else c.action_diff = std::max(c.action_diff, (action - native_action).abs().max().item<double>());
    c.action_max = std::max(c.action_max, native_action.abs().max().item<double>());
    for (int64_t b = 0; b < B; ++b) {
      if (auto* dt = dynamic_cast<rc::DtEvalPolicy*>(native.get())) c.max_cache = std::max(c.max_cache, dt->cache_length(b));
      if (auto* at = dynamic_cast<rc::AtEvalPolicy*>(native.get())) c.max_cache = std::max(c.max_cache, at->cache_length(b));
    }
    // The env's answer: a reward for this action, the episode's end.
    auto r = torch::zeros({B});
    auto done = torch::zeros({B}, torch::kBool);
    for (int64_t b = 0; b < B; ++b) {
      ++length[b];
      r[b] = 0.5f * static_cast<float>(rng.uniform_int(0, 2));
      if (length[b] >= min_episode_len && rng.uniform() < p_done) {
        done[b] = true;
        length[b] = 0;
      }
    }
    native->observe(r, done);
    reward = r;
    start = done;
    first = torch::zeros({B}, torch::kBool);
    ++c.steps;
  }
  return c;
}

}  // namespace

TEST_CASE("exported DT reproduces the native evaluation policy (release and corrected)", "[export][baselines]") {
  for (const std::string mode : {"release", "corrected"}) {
    INFO("mode " << mode);
    // 30 tokens: episodes of more than 10 steps reach n_positions and drop their oldest tokens.
    auto alg = tiny_dt(mode, 30);
    sharpen(dynamic_cast<rc::RcAlgorithm&>(*alg));
    const auto c = side_by_side(*alg, 3, 60, 0.06, 40, 5);
    INFO("episode starts " << c.episode_starts << ", logits diff " << c.param_diff);
    CHECK(c.episode_starts > 6);
    CHECK(c.max_cache == 30);
    CHECK(c.action_diff == 0);
    CHECK(c.param_diff < 1e-5);
  }
}

TEST_CASE("exported AT reproduces the native evaluation policy, context and token limit included", "[export][baselines]") {
  // 2 context episodes; 70 tokens (14 steps) are reached by the context plus the current episode,
  // so context tokens are dropped mid-episode and come back at the next episode start.
  for (int64_t n_positions : {70, 2000}) {
    INFO("n_positions " << n_positions);
    auto alg = tiny_at(n_positions, 2);
    sharpen(dynamic_cast<rc::RcAlgorithm&>(*alg));
    const auto c = side_by_side(*alg, 3, 70, 0.15, 50, 6);
    INFO("episode starts " << c.episode_starts << ", logits diff " << c.param_diff);
    CHECK(c.episode_starts > 15);
    if (n_positions == 70) CHECK(c.max_cache == 70);
    else CHECK(c.max_cache > 70);
    CHECK(c.action_diff == 0);
    CHECK(c.param_diff < 1e-5);
  }
  SECTION("no context") {
    auto alg = tiny_at(2000, 0);
    sharpen(dynamic_cast<rc::RcAlgorithm&>(*alg));
    const auto c = side_by_side(*alg, 2, 30, 0.2, 20, 7);
    CHECK(c.action_diff == 0);
    CHECK(c.param_diff < 1e-5);
  }
}

TEST_CASE("exported AT refuses mode corrected", "[export][baselines]") {
  rc::AtOptions o;
  o.model = tiny_rc("at");
  o.target_return = 1.0;
  o.mode = rc::ReturnMode::kCorrected;
  auto alg = rc::make_at(o, 1);
  try {
    export_baseline(*alg);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("at: mode: expected release"));
  }
}

TEST_CASE("exported BC-RNN reproduces the native evaluation (mode mean), across its 10-step resets", "[export][baselines]") {
  robomimic::BcRnnOptions o;
  o.observations = low_dim_keys();
  o.action_dim = 3;
  o.rnn_hidden = 12;
  o.gmm_modes = 3;
  o.batch = 4;
  robomimic::BcRnn alg(o, 3);
  // Episodes of >= 12 steps: every row goes past a 10-step reset before its episode ends.
  const auto c = side_by_side(alg, 2, 45, 0.08, 38, 8, 12);
  INFO("action diff " << c.action_diff);
  CHECK(c.episode_starts >= 4);
  CHECK(c.action_diff < 1e-5);
  CHECK(c.action_max > 0.05);
}

TEST_CASE("exported CQL reproduces tanh(mean)", "[export][baselines]") {
  robomimic::CqlOptions o;
  o.observations = low_dim_keys();
  o.action_dim = 2;
  o.actor_layers = {8, 8};
  o.critic_layers = {8};
  o.batch = 4;
  robomimic::Cql alg(o, 4);
  // The initial actor's last layer is ~1e-3: scale it so that the actions are not all ~0.
  {
    torch::NoGradGuard no_grad;
    for (auto& p : alg.actor()->named_parameters())
      if (p.key().find("linear2") != std::string::npos) p.value().mul_(500.0);
  }
  const auto c = side_by_side(alg, 3, 6, 0.3, 4, 9);
  INFO("action diff " << c.action_diff);
  CHECK(c.action_diff < 1e-5);
  CHECK(c.action_max > 0.05);
  SECTION("with a camera (ResNet-18 + spatial softmax, centre crop, BatchNorm statistics)") {
    robomimic::CqlOptions oc = o;
    oc.observations.push_back({"agentview_image", {3, 20, 20}, cec::core::DType::kUInt8});
    oc.camera.crop_height(16).crop_width(16);
    robomimic::Cql cam(oc, 6);
    {
      torch::NoGradGuard no_grad;
      for (auto& p : cam.actor()->named_parameters())
        if (p.key().find("linear2") != std::string::npos) p.value().mul_(500.0);
      for (auto& b : cam.actor()->named_buffers())  // running statistics that are not the identity
        if (b.key().find("running_var") != std::string::npos) b.value().uniform_(0.5, 2.0);
        else if (b.key().find("running_mean") != std::string::npos) b.value().uniform_(-0.2, 0.2);
    }
    const auto cc = side_by_side(cam, 2, 3, 0.3, 2, 11);
    INFO("action diff " << cc.action_diff);
    CHECK(cc.action_diff < 1e-5);
    CHECK(cc.action_max > 0.05);
  }
}

TEST_CASE("exported BCQ reproduces the best proposal given the native latents", "[export][baselines]") {
  robomimic::BcqOptions o;
  o.observations = low_dim_keys();
  o.action_dim = 2;
  o.critic_layers = {8};
  o.vae_layers = {8, 8};
  o.latent_dim = 4;
  o.eval_samples = 20;
  o.batch = 4;
  robomimic::Bcq alg(o, 5);
  const auto c = side_by_side(alg, 3, 6, 0.3, 4, 10);
  INFO("action diff " << c.action_diff);
  CHECK(c.action_diff < 1e-5);
  CHECK(c.action_max > 0.05);
  // forward() draws its own latents: a valid action of the right shape.
  auto m = export_baseline(alg);
  core::Rng rng(1);
  c10::Dict<std::string, torch::Tensor> obs;
  for (const auto& [k, v] : random_obs(o.observations, 2, rng)) obs.insert(k, v);
  auto out = m.forward({obs, torch::zeros({2}), torch::ones({2}, torch::kBool), torch::ones({2}, torch::kBool),
                        m.run_method("initial_state", int64_t{2})})
                 .toTuple();
  const auto a = out->elements()[0].toTensor();
  CHECK(a.sizes() == torch::IntArrayRef({2, 2}));
  CHECK(a.abs().max().item<double>() <= 1.0);
  CHECK(m.attr("stochastic").toBool());
  CHECK(m.attr("noise_shape").toIntVector() == std::vector<int64_t>{20, 4});
}

TEST_CASE("exported BCQ with the GMM prior reproduces the native proposals given the native noise",
          "[export][baselines][bcq]") {
  for (bool learn_weights : {true, false}) {
    INFO("prior_learn_weights " << learn_weights);
    robomimic::BcqOptions o;
    o.observations = low_dim_keys();
    o.action_dim = 2;
    o.critic_layers = {8};
    o.vae_layers = {8, 8};
    o.latent_dim = 4;
    o.eval_samples = 20;
    o.batch = 4;
    o.prior = robomimic::BcqPrior::kGmm;
    o.prior_modes = 3;
    o.prior_layers = {8};
    o.prior_learn_weights = learn_weights;
    robomimic::Bcq alg(o, 5);
    {
      // Distinct, well-separated modes with unequal weights: the mode draw changes the proposals.
      torch::NoGradGuard no_grad;
      for (auto& p : alg.vae()->named_parameters())
        if (p.key().rfind("prior.linear1", 0) == 0) p.value().mul_(5.0);
    }
    const auto c = side_by_side(alg, 3, 6, 0.3, 4, 10);
    INFO("action diff " << c.action_diff);
    CHECK(c.action_diff < 1e-5);
    CHECK(c.action_max > 0.05);
    auto m = export_baseline(alg);
    CHECK(m.attr("noise_shape").toIntVector() == std::vector<int64_t>{20, 5});
    // forward() draws its own noise; a latent-sized noise is refused, naming the expected shape.
    core::Rng rng(1);
    c10::Dict<std::string, torch::Tensor> obs;
    for (const auto& [k, v] : random_obs(o.observations, 2, rng)) obs.insert(k, v);
    const auto state = m.run_method("initial_state", int64_t{2});
    const auto start = torch::ones({2}, torch::kBool);
    const auto a = m.forward({obs, torch::zeros({2}), start, start, state}).toTuple()->elements()[0].toTensor();
    CHECK(a.sizes() == torch::IntArrayRef({2, 2}));
    CHECK(a.abs().max().item<double>() <= 1.0);
    CHECK_THROWS_WITH(m.run_method("forward_noise", obs, torch::zeros({2}), start, start, state, torch::zeros({2, 20, 4})),
                      Catch::Contains("[B, 20, 5]"));
  }
}

TEST_CASE("exported baselines: archive round trip, metadata and input errors", "[export][baselines]") {
  const fs::path dir = fs::path(CEC_BINARY_DIR) / "test_baseline_export_io";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto alg = tiny_dt("release", 100);
  sharpen(dynamic_cast<rc::RcAlgorithm&>(*alg));
  auto m = export_baseline(*alg, {"", "runs/x/checkpoints/step_00000010.pt"});
  const std::string path = (dir / "dt.pt").string();
  exporting::save_exported(m, path);
  std::string meta;
  auto loaded = exporting::load_exported(path, &meta);
  CHECK(is_exported_baseline(loaded));
  CHECK(loaded.attr("method").toStringRef() == "dt");
  CHECK(loaded.attr("preset").toStringRef() == "maze");
  CHECK(loaded.attr("interface").toStringRef() == kBaselineInterface);
  CHECK_THAT(meta, Catch::Contains("\"method\": \"dt\"") && Catch::Contains("\"target_return\": 2.5") &&
                       Catch::Contains("\"key\": \"sym\"") && Catch::Contains("\"n_actions\": 4") &&
                       Catch::Contains("step_00000010.pt") && Catch::Contains("\"interface\": \"baseline_step_v1\""));
  // The same actions from the loaded file over 12 steps with an episode boundary.
  torch::NoGradGuard no_grad;
  ExportedBaselineRunner a(m), b(loaded);
  core::Rng rng(3);
  for (int64_t t = 0; t < 12; ++t) {
    const auto obs = random_obs({{"sym", {3, 3, 3}, cec::core::DType::kUInt8}}, 2, rng);
    const auto start = torch::full({2}, t % 5 == 0, torch::kBool), first = torch::full({2}, t == 0, torch::kBool);
    const auto reward = torch::full({2}, t % 2 ? 1.0f : 0.0f);
    CHECK(a.step(obs, reward, start, first).equal(b.step(obs, reward, start, first)));
  }
  // A step does not modify its input state.
  std::map<std::string, torch::Tensor> copy;
  for (const auto& kv : a.state().toGenericDict()) copy[kv.key().toStringRef()] = kv.value().toTensor().clone();
  const auto obs = random_obs({{"sym", {3, 3, 3}, cec::core::DType::kUInt8}}, 2, rng);
  c10::Dict<std::string, torch::Tensor> obs_d;
  for (const auto& [k, v] : obs) obs_d.insert(k, v);
  const auto no = torch::zeros({2}, torch::kBool);
  (void)m.forward({obs_d, torch::zeros({2}), no, no, a.state()});
  for (const auto& kv : a.state().toGenericDict()) CHECK(kv.value().toTensor().equal(copy.at(kv.key().toStringRef())));

  // Input errors name the key, the spec and what was found.
  auto error_of = [&](c10::Dict<std::string, torch::Tensor> o, const torch::Tensor& reward, const torch::Tensor& start,
                      const c10::IValue& state) -> std::string {
    try {
      m.forward({o, reward, start, no, state});
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  CHECK_THAT(error_of(c10::Dict<std::string, torch::Tensor>(), torch::zeros({2}), no, a.state()),
             Catch::Contains("cec exported policy: obs['sym']: expected a [B, 3, 3, 3] uint8 tensor, found no such key"));
  CHECK_THAT(error_of(obs_d, torch::zeros({2}, torch::kFloat64), no, a.state()),
             Catch::Contains("cec exported policy: reward: expected a [B] float32 tensor (the reward of the previous "
                             "action) with B = 2, found shape [2] dtype float64"));
  CHECK_THAT(error_of(obs_d, torch::zeros({2}), torch::zeros({2}, torch::kInt64), a.state()),
             Catch::Contains("episode_start: expected a [B] bool tensor"));
  CHECK_THAT(error_of(obs_d, torch::zeros({2}), no, m.run_method("initial_state", int64_t{3})),
             Catch::Contains("cec exported policy: state['mask']: expected a [B, P] bool tensor with B = 2, found shape [3, 0]"));
  auto wrong = obs_d.copy();
  wrong.insert_or_assign("sym", torch::zeros({2, 3, 3, 4}, torch::kUInt8));
  CHECK_THAT(error_of(wrong, torch::zeros({2}), no, a.state()),
             Catch::Contains("obs['sym']: expected a [B, 3, 3, 3] uint8 tensor with B = 2, found shape [2, 3, 3, 4] dtype uint8"));
  fs::remove_all(dir);
}

TEST_CASE("cec-run-policy runs exported baselines on their envs (DT on a maze, BC-RNN and BCQ on Lift)", "[export][baselines][runner]") {
  const fs::path runner = fs::path(CEC_BINARY_DIR) / "cec-run-policy";
  REQUIRE(fs::exists(runner));
  const fs::path dir = fs::path(CEC_BINARY_DIR) / "test_baseline_export_runner";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto run = [&](const std::string& path, const std::string& flags) {
    const auto out = (dir / "out.txt").string();
    const int rc = std::system((runner.string() + " " + path + " " + flags + " > " + out + " 2>&1").c_str());
    const std::string text = core::read_text(out);
    INFO(text);
    CHECK(rc == 0);
    return text;
  };
  rc::DtOptions dt;
  dt.model = tiny_rc("dt");
  dt.model.observations = {cec::core::ObsSpec{"symbolic", {4, 9, 9}, cec::core::DType::kUInt8}};
  dt.model.symbolic.view(cec::models::PlaneView::kMaze);
  dt.model.n_actions = 7;
  dt.target_return = 10.0;
  auto dt_alg = rc::make_dt(dt, 2);
  exporting::save_exported(export_baseline(*dt_alg), (dir / "dt.pt").string());
  const auto dt_text = run((dir / "dt.pt").string(), "--env goal_maze --difficulty 1 --episodes 3 --seed 5 --horizon 30");
  CHECK_THAT(dt_text, Catch::Contains("(method dt, preset maze)") && Catch::Contains("episode 2: success") &&
                          Catch::Contains("summary: episodes 3"));
  robomimic::BcRnnOptions bc;
  bc.rnn_hidden = 8;
  robomimic::BcRnn bc_alg(bc, 3);
  exporting::save_exported(export_baseline(bc_alg), (dir / "bc_rnn.pt").string());
  const auto bc_text = run((dir / "bc_rnn.pt").string(), "--env lift --episodes 1 --seed 7 --horizon 12");
  CHECK_THAT(bc_text, Catch::Contains("(method bc_rnn, preset manip)") && Catch::Contains("summary: episodes 1"));
  robomimic::BcqOptions bcq;
  bcq.critic_layers = {8};
  bcq.vae_layers = {8};
  bcq.eval_samples = 4;
  robomimic::Bcq bcq_alg(bcq, 4);
  exporting::save_exported(export_baseline(bcq_alg), (dir / "bcq.pt").string());
  const auto bcq_text = run((dir / "bcq.pt").string(), "--env lift --episodes 1 --seed 7 --horizon 6");
  CHECK_THAT(bcq_text, Catch::Contains("(method bcq, preset manip)") && Catch::Contains("summary: episodes 1"));
  fs::remove_all(dir);
}

namespace {

// tests/export/run_exported.py's deterministic inputs, for its baseline mode.
c10::Dict<std::string, torch::Tensor> formula_obs(torch::jit::Module& m, int64_t t) {
  c10::Dict<std::string, torch::Tensor> obs;
  const auto keys = m.attr("obs_keys").toListRef();
  const auto shapes = m.attr("obs_shapes").toListRef();
  const auto dtypes = m.attr("obs_dtypes").toListRef();
  for (size_t i = 0; i < keys.size(); ++i) {
    std::vector<int64_t> shape{1};
    for (auto d : shapes[i].toIntVector()) shape.push_back(d);
    int64_t n = 1;
    for (auto d : shape) n *= d;
    const auto idx = torch::arange(n, torch::kInt64);
    const int64_t ii = static_cast<int64_t>(i);
    obs.insert(keys[i].toStringRef(), dtypes[i].toStringRef() == "uint8"
                                          ? ((idx * 31 + t * 17 + ii * 7) % 256).to(torch::kUInt8).reshape(shape)
                                          : torch::sin(idx.to(torch::kFloat64) * 0.1 + static_cast<double>(t))
                                                .to(torch::kFloat32)
                                                .reshape(shape));
  }
  return obs;
}

std::vector<std::vector<double>> parse_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::vector<double> row;
    for (double v; ls >> v;) row.push_back(v);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("Python's torch.jit.load runs exported baselines with the same actions", "[export][baselines][python]") {
  const std::string python = cec::test::python_with_torch();
  if (python.empty()) {
    CEC_SKIP("setup", "neither /usr/bin/python3 nor python3 can import torch (install python3-torch to run this check)");
  }
  torch::NoGradGuard no_grad;
  const fs::path dir = fs::path(CEC_BINARY_DIR) / "test_baseline_export_python";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<std::unique_ptr<Algorithm>> algs;
  algs.push_back(tiny_dt("corrected", 40));
  algs.push_back(tiny_at(60, 2));
  for (auto& a : algs) sharpen(dynamic_cast<rc::RcAlgorithm&>(*a));
  robomimic::BcRnnOptions bc;
  bc.observations = low_dim_keys();
  bc.action_dim = 3;
  bc.rnn_hidden = 8;
  bc.gmm_modes = 2;
  algs.push_back(std::make_unique<robomimic::BcRnn>(bc, 1));
  robomimic::BcqOptions bcq;
  bcq.observations = low_dim_keys();
  bcq.action_dim = 2;
  bcq.critic_layers = {8};
  bcq.vae_layers = {8};
  bcq.latent_dim = 3;
  bcq.eval_samples = 6;
  algs.push_back(std::make_unique<robomimic::Bcq>(bcq, 2));
  bcq.prior = robomimic::BcqPrior::kGmm;  // the GMM prior's mode draw and latents under Python's torch too
  bcq.prior_modes = 3;
  bcq.prior_layers = {8};
  algs.push_back(std::make_unique<robomimic::Bcq>(bcq, 3));
  const int64_t steps = 24;
  std::string cmd = python + " " + std::string(CEC_SOURCE_DIR) + "/tests/export/run_exported.py";
  std::vector<std::pair<std::string, std::vector<std::vector<double>>>> want;
  for (auto& alg : algs) {
    auto m = export_baseline(*alg);
    const std::string name = alg->method() + std::to_string(want.size());  // two BCQs
    const std::string path = (dir / (name + ".pt")).string(), out = (dir / (name + ".txt")).string();
    exporting::save_exported(m, path);
    auto loaded = torch::jit::load(path);
    c10::IValue state = loaded.run_method("initial_state", int64_t{1});
    std::vector<std::vector<double>> rows;
    for (int64_t t = 0; t < steps; ++t) {
      const auto reward = torch::full({1}, t % 3 == 1 ? 1.0f : 0.0f);
      const auto start = torch::full({1}, t % 7 == 0, torch::kBool), first = torch::full({1}, t == 0, torch::kBool);
      c10::IValue out_v;
      if (loaded.attr("stochastic").toBool()) {
        std::vector<int64_t> shape{1};
        for (auto d : loaded.attr("noise_shape").toIntVector()) shape.push_back(d);
        int64_t n = 1;
        for (auto d : shape) n *= d;
        const auto noise =
            torch::sin(torch::arange(n, torch::kFloat64) * 0.37 + static_cast<double>(t)).to(torch::kFloat32).reshape(shape);
        out_v = loaded.run_method("forward_noise", formula_obs(loaded, t), reward, start, first, state, noise);
      } else {
        out_v = loaded.forward({formula_obs(loaded, t), reward, start, first, state});
      }
      const auto tup = out_v.toTuple();
      state = tup->elements()[1];
      const auto flat = tup->elements()[0].toTensor().reshape({-1}).to(torch::kFloat64).contiguous();
      rows.emplace_back(flat.data_ptr<double>(), flat.data_ptr<double>() + flat.numel());
    }
    want.emplace_back(out, rows);
    cmd += " " + path + " " + std::to_string(steps) + " " + out;
  }
  REQUIRE(std::system(cmd.c_str()) == 0);
  for (const auto& [out, rows] : want) {
    INFO(out);
    const auto got = parse_rows(core::read_text(out));
    REQUIRE(got.size() == rows.size());
    double diff = 0;
    for (size_t t = 0; t < rows.size(); ++t) {
      REQUIRE(got[t].size() == rows[t].size());
      for (size_t j = 0; j < rows[t].size(); ++j) diff = std::max(diff, std::abs(got[t][j] - rows[t][j]));
    }
    CHECK(diff < 1e-5);
  }
  fs::remove_all(dir);
}
