// The TorchScript twin of the DT / AT evaluation policies (DtEvalPolicy, AtEvalPolicy in mode
// "release"), for cec/baselines/baseline_export.h: RcModel's embeddings and read-out (rc_model.h)
// around the GPT twin (gpt_script.h), with each run's KV cache and bookkeeping as explicit state.
#pragma once
#include <string>

#include "cec/baselines/baseline_script.h"
#include "cec/baselines/rc/at.h"
#include "cec/baselines/rc/dt.h"

namespace cec::baselines::rc {

// What the evaluation step of DT or AT needs besides the model.
struct RcScriptOptions {
  double target_return = 0;
  // DT: release (R = target) or corrected (R = target - reward so far); AT: release only.
  ReturnMode mode = ReturnMode::kRelease;
  // Finished episodes kept as context (AT's eval_context_episodes; DT: 0, every episode alone).
  int64_t context_episodes = 0;
};

// The generated source (TorchScript) of the exported DT / AT policy of `model`.
std::string rc_policy_source(const RcModelImpl& model, const RcScriptOptions& options);

// The exports of a trained DT / AT (weights of model(), target_return(), the method's options).
// AT in mode "corrected" (re-encoding the context at every episode start) is refused: cec::InputError
// naming at.mode.
BaselineScript dt_script(const Dt& dt);
BaselineScript at_script(const At& at);

}  // namespace cec::baselines::rc
