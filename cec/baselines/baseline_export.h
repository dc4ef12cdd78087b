// TorchScript export of a trained baseline (docs/export.md "Baselines"): one torch::jit::Module
// per run whose step reproduces the method's native evaluation policy (make_eval_policy with
// greedy settings) as a function of its inputs. The emitters live beside the models
// (rc/rc_script.h, robomimic/robomimic_script.h); cec/export does the packaging and the I/O
// (save_exported / load_exported work on these modules too).
#pragma once
#include <torch/script.h>
#include <torch/torch.h>

#include <map>
#include <memory>
#include <string>

#include "cec/baselines/algorithm.h"
#include "cec/baselines/baseline_script.h"
#include "cec/export/policy_export.h"

namespace cec::baselines {

// The method's export before packaging (dispatch on algorithm.method()). Errors: a method without
// an export, AT in mode "corrected" (cec::InputError naming the key).
BaselineScript baseline_script(Algorithm& algorithm);  // the method's own export (method_registry.h)
torch::jit::Module export_baseline(Algorithm& algorithm, const exporting::ExportOptions& options = {});

// True for a module export_baseline() made (its `method` attribute is a baseline's).
bool is_exported_baseline(const torch::jit::Module& module);

// The settings of the native evaluation policy an export reproduces: greedy, and for GMM
// policies the most likely mode's mean (gmm_eval: mode).
EvalSettings export_eval_settings(uint64_t seed = 0);

// An exported baseline driven step by step with its own state (batch fixed by the first step).
class ExportedBaselineRunner {
 public:
  explicit ExportedBaselineRunner(torch::jit::Module module) : module_(std::move(module)) {}
  // One forward() (or forward_noise() when noise is defined): actions [B] int64 or [B, A].
  // obs: key -> [B, ...]; reward [B] float32 (the previous action's); episode_start, first [B] bool.
  // The state starts as initial_state(B) and is reset by `first` where the module says so.
  torch::Tensor step(const std::map<std::string, torch::Tensor>& obs, const torch::Tensor& reward,
                     const torch::Tensor& episode_start, const torch::Tensor& first,
                     const torch::Tensor& noise = torch::Tensor());
  // distribution() of the same step without advancing (DT/AT: {"logits"}, BC-RNN: the GMM, CQL:
  // {"mean", "std"}); BCQ has none.
  c10::Dict<std::string, torch::Tensor> distribution(const std::map<std::string, torch::Tensor>& obs,
                                                     const torch::Tensor& reward, const torch::Tensor& episode_start,
                                                     const torch::Tensor& first);
  const c10::IValue& state() const { return state_; }
  torch::jit::Module& module() { return module_; }

 private:
  c10::IValue ensure_state(int64_t batch);
  torch::jit::Module module_;
  c10::IValue state_;
};

// The first step of the native evaluation policy (export_eval_settings(0), run 0, zero
// observations) against the exported module's: the largest difference of the logits (DT/AT) or
// of the actions (the continuous methods); a discrete action that differs is a cec::Error.
double first_step_check(Algorithm& algorithm, torch::jit::Module& module);

}  // namespace cec::baselines
