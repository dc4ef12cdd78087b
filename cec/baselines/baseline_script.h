// What every exported baseline shares (docs/export.md "Baselines"): the step interface
//   initial_state(batch: int) -> Dict[str, Tensor]
//   forward(obs, reward, episode_start, first, state) -> Tuple[Tensor, Dict[str, Tensor]]
// its input checks, and the packaging of a method's generated source and networks into one
// torch::jit::Module with the metadata of cec/export (the method emitters live beside their
// models: rc/rc_script.h, robomimic/robomimic_script.h).
#pragma once
#include <torch/script.h>
#include <torch/torch.h>

#include <string>
#include <utility>
#include <vector>

#include "cec/export/policy_export.h"
#include "cec/export/script_writer.h"
#include "models/obs_spec.h"

namespace cec::baselines {

// The interface name stored in the `interface` attribute.
inline constexpr const char* kBaselineInterface = "baseline_step_v1";
// The arguments of forward() and of every method that takes one step.
inline constexpr const char* kStepArgs =
    "obs: Dict[str, Tensor], reward: Tensor, episode_start: Tensor, first: Tensor, state: Dict[str, Tensor]";

// `def _check_inputs(self, obs, reward, episode_start, first) -> int`: first, episode_start
// [B] bool, reward [B] float32 and every observation key; returns B. Also emits _dtype_name.
void step_input_check_method(exporting::script::Writer& W, const std::vector<core::ObsSpec>& spec);

// A method's export before packaging.
struct BaselineScript {
  std::string method;  // the method's name (Algorithm::method)
  std::string source;  // TorchScript source of every method
  // The networks whose weights the source reads, each under its prefix (Writer::add_weights).
  std::vector<std::pair<std::string, const torch::nn::Module*>> weights;
  std::vector<core::ObsSpec> observations;
  models::ActionSpec action;
  std::string default_preset;   // "maze" or "manip"
  std::string options_json;     // the method's options (fields_json)
  std::string evaluation_json;  // what the evaluation step uses besides the options (target return, ...)
  bool stochastic = false;      // forward() draws noise (BCQ); forward_noise() takes it explicitly
  std::vector<int64_t> noise_shape;  // per row, for forward_noise (BCQ: [eval_samples, noise_dim()])
};

// The module: the weights copied in, the metadata attributes (register_common_attributes plus
// method, interface, stochastic, noise_shape, options_json, evaluation_json), the source defined.
torch::jit::Module package_baseline(const BaselineScript& script, const exporting::ExportOptions& options);

}  // namespace cec::baselines
