// Baseline export: dispatch to the method's emitter, packaging, and the drivers the CLI's
// self-check and the tests run the exported module with.
#include "cec/baselines/baseline_export.h"

#include <algorithm>

#include "cec/baselines/robomimic/robomimic_script.h"
#include "cec/core/error.h"
#include "cec/train/train_config.h"

namespace cec::baselines {

torch::jit::Module export_baseline(Algorithm& algorithm, const exporting::ExportOptions& options) {
  return package_baseline(baseline_script(algorithm), options);
}

bool is_exported_baseline(const torch::jit::Module& module) {
  if (!module.hasattr("method")) return false;
  const auto m = module.attr("method").toStringRef();
  return m != train::kCecMethod;
}

EvalSettings export_eval_settings(uint64_t seed) {
  EvalSettings s;
  s.greedy = true;
  s.seed = seed;
  s.gmm_mode = true;
  return s;
}

namespace {
c10::Dict<std::string, torch::Tensor> to_dict(const std::map<std::string, torch::Tensor>& obs) {
  c10::Dict<std::string, torch::Tensor> d;
  for (const auto& [k, v] : obs) d.insert(k, v);
  return d;
}
}  // namespace

c10::IValue ExportedBaselineRunner::ensure_state(int64_t batch) {
  if (state_.isNone()) state_ = module_.run_method("initial_state", batch);
  return state_;
}

torch::Tensor ExportedBaselineRunner::step(const std::map<std::string, torch::Tensor>& obs, const torch::Tensor& reward,
                                           const torch::Tensor& episode_start, const torch::Tensor& first,
                                           const torch::Tensor& noise) {
  torch::NoGradGuard no_grad;
  const auto state = ensure_state(first.size(0));
  c10::IValue out = noise.defined()
                        ? module_.run_method("forward_noise", to_dict(obs), reward, episode_start, first, state, noise)
                        : module_.forward({to_dict(obs), reward, episode_start, first, state});
  const auto t = out.toTuple();
  state_ = t->elements()[1];
  return t->elements()[0].toTensor();
}

c10::Dict<std::string, torch::Tensor> ExportedBaselineRunner::distribution(const std::map<std::string, torch::Tensor>& obs,
                                                                           const torch::Tensor& reward,
                                                                           const torch::Tensor& episode_start,
                                                                           const torch::Tensor& first) {
  torch::NoGradGuard no_grad;
  const auto state = ensure_state(first.size(0));
  const auto out = module_.run_method("distribution", to_dict(obs), reward, episode_start, first, state).toTuple();
  c10::Dict<std::string, torch::Tensor> params;
  for (const auto& kv : out->elements()[0].toGenericDict()) params.insert(kv.key().toStringRef(), kv.value().toTensor());
  return params;
}

double first_step_check(Algorithm& algorithm, torch::jit::Module& module) {
  torch::NoGradGuard no_grad;
  const auto script = baseline_script(algorithm);
  auto native = algorithm.make_eval_policy(export_eval_settings(0));
  native->begin(1, 0);
  std::map<std::string, torch::Tensor> obs;
  for (const auto& k : script.observations) {
    std::vector<int64_t> shape{1};
    shape.insert(shape.end(), k.shape.begin(), k.shape.end());
    obs[k.key] = torch::zeros(shape, core::to_torch(k.dtype));
  }
  const auto start = torch::ones({1}, torch::kBool);
  const auto reward = torch::zeros({1}, torch::kFloat32);
  torch::Tensor noise;
  if (script.stochastic) {  // BCQ: its proposals' latents, drawn as its native evaluation draws them
    auto rngs = eval::run_rngs(0, 1, 0);
    noise = robomimic::bcq_eval_latents(rngs, script.noise_shape[0], script.noise_shape[1]);
  }
  const auto native_action = native->act(obs, start);
  ExportedBaselineRunner runner(module);
  if (script.action.discrete) {
    const auto params = runner.distribution(obs, reward, start, start);
    const auto action = runner.step(obs, reward, start, start);
    torch::Tensor native_logits;
    if (auto* logits = dynamic_cast<LogitsPolicy*>(native.get())) native_logits = logits->last_logits();
    check(native_logits.defined(), "first_step_check: the native evaluation policy of " + script.method +
                                       " keeps no logits (baselines::LogitsPolicy)");
    if (!action.equal(native_action.to(torch::kInt64)))
      throw Error("export check: the exported action " + std::to_string(action[0].item<int64_t>()) +
                  " differs from the native one " + std::to_string(native_action[0].item<int64_t>()));
    return (params.at("logits") - native_logits.reshape(params.at("logits").sizes())).abs().max().item<double>();
  }
  const auto action = runner.step(obs, reward, start, start, noise);
  return (action - native_action.reshape(action.sizes())).abs().max().item<double>();
}

}  // namespace cec::baselines
