// `cec export RUN_OR_CHECKPOINT --out policy.pt`: writes a trained CEC policy as a TorchScript
// module (cec/export, docs/export.md), then loads the file back and runs one step as a check.
#include <torch/script.h>
#include <torch/torch.h>

#include <cstdio>

#include "cec/cli/command.h"
#include "cec/cli/policy_loading.h"
#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/core/json.h"
#include "cec/export/policy_export.h"

namespace {

// One step of the file as loaded back, on zero observations: proves the archive is complete.
void self_check(const std::string& path) {
  torch::NoGradGuard no_grad;
  auto m = cec::exporting::load_exported(path);
  c10::Dict<std::string, torch::Tensor> obs;
  const auto keys = m.attr("obs_keys").toListRef();
  const auto shapes = m.attr("obs_shapes").toListRef();
  const auto dtypes = m.attr("obs_dtypes").toListRef();
  for (size_t i = 0; i < keys.size(); ++i) {
    auto shape = shapes[i].toIntVector();
    shape.insert(shape.begin(), 1);
    obs.insert(keys[i].toStringRef(),
               torch::zeros(shape, dtypes[i].toStringRef() == "uint8" ? torch::kUInt8 : torch::kFloat32));
  }
  const c10::IValue prev = m.attr("uses_prev_action").toBool() ? c10::IValue(torch::full({1}, -1, torch::kInt64))
                                                               : c10::IValue();
  m.forward({obs, prev, torch::ones({1}, torch::kBool), m.run_method("initial_state", int64_t{1})});
}

int run_export(const std::vector<std::string>& argv) {
  cec::core::Args args(argv);
  args.allow_only({"--out", "--preset"});
  const std::string source = args.positional(0, "RUN_OR_CHECKPOINT (a CEC run folder or checkpoint file)");
  if (!args.has("--out")) cec::fail_input("cec export", "--out", "the path of the file to write (policy.pt)", "none");
  const std::string out = args.get("--out");
  std::string checkpoint;
  auto policy = cec::cli::load_cec_policy(source, &checkpoint);
  policy->eval();
  auto module = cec::exporting::export_policy(*policy, {args.get("--preset", ""), checkpoint});
  cec::exporting::save_exported(module, out);
  self_check(out);
  int64_t params = 0;
  for (const auto& p : policy->parameters()) params += p.numel();
  std::printf("%s\n", cec::core::JsonLine()
                          .add("exported", out)
                          .add("checkpoint", checkpoint)
                          .add("preset", module.attr("preset").toStringRef())
                          .add("parameters", params)
                          .add("memory_slots", module.attr("memory_slots").toInt())
                          .add_raw("observation_spec", module.attr("observation_spec_json").toStringRef())
                          .add_raw("action_spec", module.attr("action_spec_json").toStringRef())
                          .str()
                          .c_str());
  return 0;
}

}  // namespace

CEC_COMMAND("export", "write a trained CEC policy as a TorchScript module (docs/export.md)",
            "cec export RUN_OR_CHECKPOINT --out policy.pt [--preset NAME]\n"
            "  RUN_OR_CHECKPOINT  a CEC training run folder (its newest checkpoint) or a checkpoint file;\n"
            "                     the policy options come from the run's config.yaml\n"
            "  --out              the file to write (TorchScript archive with the metadata)\n"
            "  --preset           name recorded in the metadata (default: maze for categorical, manip for GMM)\n"
            "The file is loaded back and stepped once before the command reports success.\n"
            "Run it with `cec-run-policy policy.pt --env TASK` or torch.jit.load in Python.",
            run_export);
