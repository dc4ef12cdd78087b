// Every method `cec train` trains, as peers (methods.h).
#include "cec/experiment/methods.h"

#include <torch/script.h>

#include <algorithm>

#include "cec/baselines/baseline_config.h"
#include "cec/baselines/baseline_export.h"
#include "cec/baselines/method_registry.h"
#include "cec/core/error.h"
#include "cec/core/json.h"
#include "cec/core/yaml_bind.h"
#include "cec/dist/group.h"
#include "cec/eval/cec_eval_policy.h"
#include "cec/export/policy_export.h"
#include "cec/train/checkpoint.h"
#include "cec/train/train_run.h"

namespace cec::experiment {

namespace {

constexpr double kExportTolerance = 1e-4;

std::string trained_line(const std::string& run_dir, const std::string& method, int64_t from, int64_t to) {
  return "trained " + run_dir + (method.empty() ? "" : " (" + method + ")") + ": steps " + std::to_string(from) +
         " -> " + std::to_string(to);
}

// ---- CEC -------------------------------------------------------------------------------------

// One step of the exported file as loaded back, on zero observations from an empty memory, against
// the native fp32 path (forward with T = 1): proves the archive is complete and the weights are the
// policy's. Returns the largest difference of the distribution parameters.
double cec_first_step_diff(const std::string& path, models::CecPolicyImpl& policy) {
  torch::NoGradGuard no_grad;
  auto m = exporting::load_exported(path);
  c10::Dict<std::string, torch::Tensor> obs;
  models::ObsMap obs_bt;
  for (const auto& k : policy.observation_spec()) {
    std::vector<int64_t> shape{1};
    shape.insert(shape.end(), k.shape.begin(), k.shape.end());
    const auto x = torch::zeros(shape, core::to_torch(k.dtype));
    obs.insert(k.key, x);
    obs_bt[k.key] = x.unsqueeze(1);
  }
  const bool uses_prev = policy.options().use_prev_action();
  const auto prev = torch::full({1}, -1, torch::kInt64);
  const auto first = torch::ones({1}, torch::kBool);
  auto out = m.run_method("distribution", obs, uses_prev ? c10::IValue(prev) : c10::IValue(), first,
                          m.run_method("initial_state", int64_t{1}))
                 .toTuple();
  const auto params = out->elements()[0].toGenericDict();
  const auto native = policy.forward(obs_bt, uses_prev ? prev.unsqueeze(1) : torch::Tensor(), first.unsqueeze(1),
                                     policy.initial_state(1));
  auto diff = [](const torch::Tensor& a, const torch::Tensor& b) {
    return (a - b.reshape(a.sizes())).abs().max().item<double>();
  };
  if (native.params.is_categorical()) return diff(params.at("logits").toTensor(), native.params.logits_na);
  return std::max({diff(params.at("means").toTensor(), native.params.means_nka),
                   diff(params.at("scales").toTensor(), native.params.scales_nka),
                   diff(params.at("mix_logits").toTensor(), native.params.mix_logits_nk)});
}

TrainedMethod cec_method() {
  TrainedMethod m;
  m.name = models::kCecMethod;
  m.takes_memory_rule = true;
  m.train = [](const config::AnyTrainConfig& any, bool resume, const std::string& file) {
    const train::TrainConfig& config = *any.cec;
    const auto result = train::run_training(config, resume, config::run_config_yaml(config), file);
    if (const auto group = dist::world(); group && !group->is_lead()) return std::string();
    return trained_line(result.run_dir, "", result.start_step, result.steps_done);
  };
  m.load = [](TrainedRun& run) {
    const auto config = config::load_options<train::TrainConfig>(run.files.config, {});
    run.cec.emplace(config.policy);
    train::load_model_weights(run.files.checkpoint, **run.cec);
  };
  m.eval_policy = [](TrainedRun& run, const PolicySettings& s) -> std::unique_ptr<eval::EvalPolicy> {
    return std::make_unique<eval::CecEvalPolicy>(*run.cec, s.reset_each_episode.value_or(false), s.name, s.greedy,
                                                  s.seed, s.gmm_mode);
  };
  m.export_run = [](TrainedRun& run, const std::string& out, const std::string& preset) {
    auto& policy = *run.cec;
    policy->eval();
    auto module = exporting::export_policy(*policy, {preset, run.files.checkpoint});
    exporting::save_exported(module, out);
    const double check_diff = cec_first_step_diff(out, *policy);
    if (!(check_diff < kExportTolerance))
      throw Error("cec export: " + out + " does not reproduce the policy: its first step differs by " +
                  std::to_string(check_diff) + " (tolerance 1e-4) from the native model");
    int64_t params = 0;
    for (const auto& p : policy->parameters()) params += p.numel();
    return core::JsonLine()
        .add("exported", out)
        .add("checkpoint", run.files.checkpoint)
        .add("preset", module.attr("preset").toStringRef())
        .add("parameters", params)
        .add("memory_slots", module.attr("memory_slots").toInt())
        .add("check_max_abs_diff", check_diff)
        .add_raw("observation_spec", module.attr("observation_spec_json").toStringRef())
        .add_raw("action_spec", module.attr("action_spec_json").toStringRef())
        .str();
  };
  return m;
}

// ---- a method of the registry ----------------------------------------------------------------

// Its policy, scored as the paper scores baselines (plain success); owns the method's networks.
class RegisteredPolicy : public eval::EvalPolicy {
 public:
  RegisteredPolicy(std::unique_ptr<baselines::Algorithm> algorithm, std::unique_ptr<eval::EvalPolicy> policy)
      : algorithm_(std::move(algorithm)), policy_(std::move(policy)) {}
  void begin(int64_t runs, int64_t first_run) override { policy_->begin(runs, first_run); }
  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& episode_start_r) override {
    return policy_->act(obs_r, episode_start_r);
  }
  void observe(const torch::Tensor& reward_r, const torch::Tensor& done_r) override { policy_->observe(reward_r, done_r); }
  std::string name() const override { return policy_->name(); }
  bool scored_by_window() const override { return false; }

 private:
  std::unique_ptr<baselines::Algorithm> algorithm_;  // owns the networks the policy may refer to
  std::unique_ptr<eval::EvalPolicy> policy_;
};

TrainedMethod registered_method(const baselines::MethodEntry& entry) {
  TrainedMethod m;
  m.name = entry.name;
  m.train = [](const config::AnyTrainConfig& any, bool resume, const std::string& file) {
    const auto& config = *any.baseline;
    if (const auto job = dist::env_from_process(); job && job->world_size > 1)
      fail_input("environment", "WORLD_SIZE",
                 "1 for method " + config.method + " (data-parallel training covers method cec; docs/distributed.md)",
                 std::to_string(job->world_size));
    const auto result = baselines::run_baseline_training(config, resume, config::run_config_yaml(config), file);
    return trained_line(result.run_dir, config.method, result.start_step, result.steps_done);
  };
  m.load = [](TrainedRun& run) {
    const auto config = config::load_baseline_config(run.files.config, {}, true);
    baselines::validate(config, run.files.config);
    run.baseline = baselines::make_algorithm(config);
    baselines::load_baseline_checkpoint(run.files.checkpoint, *run.baseline);
  };
  m.eval_policy = [](TrainedRun& run, const PolicySettings& s) -> std::unique_ptr<eval::EvalPolicy> {
    auto policy = run.baseline->make_eval_policy(baselines::EvalSettings{s.greedy, s.seed, s.name, s.gmm_mode});
    return std::make_unique<RegisteredPolicy>(std::move(run.baseline), std::move(policy));
  };
  // The method's export, checked against its native evaluation policy's first step (logits for a
  // discrete method, actions for a continuous one; BCQ with the native latents).
  m.export_run = [](TrainedRun& run, const std::string& out, const std::string& preset) {
    baselines::Algorithm& algorithm = *run.baseline;
    auto module = baselines::export_baseline(algorithm, {preset, run.files.checkpoint});
    exporting::save_exported(module, out);
    auto loaded = exporting::load_exported(out);
    const double check_diff = baselines::first_step_check(algorithm, loaded);
    if (!(check_diff < kExportTolerance))
      throw Error("cec export: " + out + " does not reproduce the " + algorithm.method() +
                  " policy: its first step differs by " + std::to_string(check_diff) +
                  " (tolerance 1e-4) from the native evaluation policy");
    int64_t params = 0;
    for (const auto& p : module.parameters()) params += p.numel();
    return core::JsonLine()
        .add("exported", out)
        .add("checkpoint", run.files.checkpoint)
        .add("method", algorithm.method())
        .add("preset", module.attr("preset").toStringRef())
        .add("parameters", params)
        .add("check_max_abs_diff", check_diff)
        .add("check_compares", module.attr("action_discrete").toBool() ? "logits" : "actions")
        .add_raw("observation_spec", module.attr("observation_spec_json").toStringRef())
        .add_raw("action_spec", module.attr("action_spec_json").toStringRef())
        .add_raw("evaluation", module.attr("evaluation_json").toStringRef())
        .str();
  };
  return m;
}

}  // namespace

std::vector<TrainedMethod> trained_methods() {
  std::vector<TrainedMethod> out{cec_method()};
  for (const auto& entry : baselines::registered_methods()) out.push_back(registered_method(entry));
  return out;
}

TrainedMethod find_trained_method(const std::string& name, const std::string& where) {
  std::vector<TrainedMethod> all = trained_methods();
  std::string names;
  for (auto& m : all) {
    if (m.name == name) return std::move(m);
    names += (names.empty() ? "" : ", ") + m.name;
  }
  fail_input(where, "method", "one of: " + names + " (the methods this binary has)", "'" + name + "'");
}

std::string train_config_method(const config::AnyTrainConfig& config) {
  return config.cec ? std::string(models::kCecMethod) : config.baseline->method;
}

}  // namespace cec::experiment
