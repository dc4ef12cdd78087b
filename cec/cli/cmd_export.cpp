// `cec export RUN_OR_CHECKPOINT --out policy.pt`: writes a trained CEC policy or baseline (DT, AT,
// BC-RNN, BCQ, CQL: the run's config.yaml names its method) as a TorchScript module (cec/export,
// cec/baselines/baseline_export.h, docs/export.md), then loads the file back and checks one step
// against the native model.
#include <torch/script.h>
#include <torch/torch.h>

#include <algorithm>
#include <cstdio>

#include "cec/baselines/baseline_export.h"
#include "cec/cli/command.h"
#include "cec/experiment/policy_loading.h"
#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/core/json.h"
#include "cec/export/policy_export.h"

namespace {

// One step of the file as loaded back, on zero observations from an empty memory, against the
// native fp32 path (forward with T = 1): proves the archive is complete and the weights are the
// policy's. Returns the largest difference of the distribution parameters.
double self_check(const std::string& path, cec::models::CecPolicyImpl& policy) {
  torch::NoGradGuard no_grad;
  auto m = cec::exporting::load_exported(path);
  c10::Dict<std::string, torch::Tensor> obs;
  cec::models::ObsMap obs_bt;
  for (const auto& k : policy.observation_spec()) {
    std::vector<int64_t> shape{1};
    shape.insert(shape.end(), k.shape.begin(), k.shape.end());
    const auto x = torch::zeros(shape, cec::core::to_torch(k.dtype));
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

// A baseline run: the method's export, checked against its native evaluation policy's first step
// (logits for DT / AT, actions for the continuous methods; BCQ with the native latents).
int export_baseline_run(cec::baselines::Algorithm& algorithm, const std::string& checkpoint, const std::string& out,
                        const std::string& preset) {
  auto module = cec::baselines::export_baseline(algorithm, {preset, checkpoint});
  cec::exporting::save_exported(module, out);
  auto loaded = cec::exporting::load_exported(out);
  const double check_diff = cec::baselines::first_step_check(algorithm, loaded);
  if (!(check_diff < 1e-4))
    throw cec::Error("cec export: " + out + " does not reproduce the " + algorithm.method() +
                     " policy: its first step differs by " + std::to_string(check_diff) +
                     " (tolerance 1e-4) from the native evaluation policy");
  int64_t params = 0;
  for (const auto& p : module.parameters()) params += p.numel();
  std::printf("%s\n", cec::core::JsonLine()
                          .add("exported", out)
                          .add("checkpoint", checkpoint)
                          .add("method", algorithm.method())
                          .add("preset", module.attr("preset").toStringRef())
                          .add("parameters", params)
                          .add("check_max_abs_diff", check_diff)
                          .add("check_compares", module.attr("action_discrete").toBool() ? "logits" : "actions")
                          .add_raw("observation_spec", module.attr("observation_spec_json").toStringRef())
                          .add_raw("action_spec", module.attr("action_spec_json").toStringRef())
                          .add_raw("evaluation", module.attr("evaluation_json").toStringRef())
                          .str()
                          .c_str());
  return 0;
}

int run_export(const std::vector<std::string>& argv) {
  cec::core::Args args(argv);
  args.allow_only({"--out", "--preset"});
  const std::string source = args.positional(0, "RUN_OR_CHECKPOINT (a CEC or baseline run folder or checkpoint file)");
  if (!args.has("--out")) cec::fail_input("cec export", "--out", "the path of the file to write (policy.pt)", "none");
  const std::string out = args.get("--out");
  // One loader for every method's run: config.yaml's method decides what is exported.
  auto run = cec::experiment::load_run(source);
  const std::string& checkpoint = run.files.checkpoint;
  if (run.baseline) return export_baseline_run(*run.baseline, checkpoint, out, args.get("--preset", ""));
  auto& policy = *run.cec;
  policy->eval();
  auto module = cec::exporting::export_policy(*policy, {args.get("--preset", ""), checkpoint});
  cec::exporting::save_exported(module, out);
  const double check_diff = self_check(out, *policy);
  if (!(check_diff < 1e-4))
    throw cec::Error("cec export: " + out + " does not reproduce the policy: its first step differs by " +
                     std::to_string(check_diff) + " (tolerance 1e-4) from the native model");
  int64_t params = 0;
  for (const auto& p : policy->parameters()) params += p.numel();
  std::printf("%s\n", cec::core::JsonLine()
                          .add("exported", out)
                          .add("checkpoint", checkpoint)
                          .add("preset", module.attr("preset").toStringRef())
                          .add("parameters", params)
                          .add("memory_slots", module.attr("memory_slots").toInt())
                          .add("check_max_abs_diff", check_diff)
                          .add_raw("observation_spec", module.attr("observation_spec_json").toStringRef())
                          .add_raw("action_spec", module.attr("action_spec_json").toStringRef())
                          .str()
                          .c_str());
  return 0;
}

}  // namespace

CEC_COMMAND("export", "write a trained CEC policy or baseline as a TorchScript module (docs/export.md)",
            "cec export RUN_OR_CHECKPOINT --out policy.pt [--preset NAME]\n"
            "  RUN_OR_CHECKPOINT  a CEC or baseline (dt, at, bc_rnn, bcq, cql) training run folder (its newest\n"
            "                     checkpoint) or a checkpoint file; the options come from the run's config.yaml\n"
            "  --out              the file to write (TorchScript archive with the metadata)\n"
            "  --preset           name recorded in the metadata (default: maze for discrete actions, manip otherwise)\n"
            "The file is loaded back and its first step compared with the native model's (within 1e-4;\n"
            "for a baseline, its native evaluation policy's, as `cec eval` runs it with greedy settings).\n"
            "Run it with `cec-run-policy policy.pt --env TASK` or torch.jit.load in Python.",
            run_export);
