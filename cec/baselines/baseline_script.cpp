// The shared step interface of the exported baselines and their packaging.
#include "cec/baselines/baseline_script.h"

#include <set>

namespace cec::baselines {

using namespace exporting::script;

void step_input_check_method(Writer& W, const std::vector<core::ObsSpec>& spec) {
  dtype_name_method(W);
  W.line(0, "def _check_inputs(self, obs: Dict[str, Tensor], reward: Tensor, episode_start: Tensor, first: Tensor) -> int:");
  W.line(1, "# Every input is checked before any work, so an error names the key, the spec and the value.");
  check_vector(W, 1, "first", kBool, "a [B] bool tensor (true at the first step of a run)", /*define_batch=*/true);
  check_vector(W, 1, "episode_start", kBool, "a [B] bool tensor (true at the first step of every episode)");
  check_vector(W, 1, "reward", kFloat32, "a [B] float32 tensor (the reward of the previous action)");
  check_obs(W, 1, spec);
  W.line(1, "return B");
  W.blank();
}

torch::jit::Module package_baseline(const BaselineScript& s, const exporting::ExportOptions& options) {
  torch::jit::Module m("CecExportedBaseline");
  std::set<std::string> used;
  for (const auto& [prefix, module] : s.weights) copy_weights(m, *module, prefix, used);
  register_common_attributes(m, exporting::kFormatVersion, options.preset.empty() ? s.default_preset : options.preset,
                             options.source, s.observations, s.action);
  m.register_attribute("method", c10::StringType::get(), s.method);
  m.register_attribute("interface", c10::StringType::get(), std::string(kBaselineInterface));
  m.register_attribute("stochastic", c10::BoolType::get(), s.stochastic);
  m.register_attribute("noise_shape", c10::ListType::ofInts(), c10::List<int64_t>(s.noise_shape));
  m.register_attribute("options_json", c10::StringType::get(), s.options_json);
  m.register_attribute("evaluation_json", c10::StringType::get(), s.evaluation_json);
  m.define(s.source);
  m.eval();
  return m;
}

}  // namespace cec::baselines
