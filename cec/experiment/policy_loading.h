// Loads a trained policy for evaluation from what the other commands write: a CEC training run
// (its folder or one of its checkpoints, with the run's config.yaml) or a PPO policy file.
#pragma once
#include <memory>
#include <optional>
#include <string>

#include "cec/baselines/algorithm.h"
#include "cec/eval/eval_modes.h"
#include "cec/eval/eval_policy.h"
#include "models/cec_policy.h"

namespace cec::experiment {

// A CEC run folder -> its newest checkpoint; a checkpoint file -> itself. The policy options come
// from <run>/config.yaml. Errors name the path.
models::CecPolicy load_cec_policy(const std::string& run_or_checkpoint, std::string* checkpoint_used = nullptr);

// A baseline's training run (config.yaml with method dt, at, bc_rnn, bcq or cql) or one of its
// checkpoints -> the trained method (its networks and kept statistics). Errors name the path.
std::unique_ptr<baselines::Algorithm> load_baseline_algorithm(const std::string& run_or_checkpoint,
                                                              std::string* checkpoint_used = nullptr);

// True when `path` is a run folder or checkpoint whose run's config.yaml names a baseline method.
bool is_baseline_run(const std::string& path);

// A baseline's training run (config.yaml with method dt, at, bc_rnn, bcq or cql) -> its policy with
// the method's own evaluation rules (docs/baselines.md), scored by plain success.
std::unique_ptr<eval::EvalPolicy> load_baseline_policy(const std::string& run_or_checkpoint,
                                                       const baselines::EvalSettings& settings,
                                                       std::string* checkpoint_used = nullptr);

// The file load_eval_policy(kind, path) reads: a CEC or baseline run folder's newest checkpoint,
// a checkpoint file itself, a PPO run folder's policy_final.pt or a policy file. Reads no weights;
// the same input errors as loading.
std::string resolve_policy_file(eval::PolicyKind kind, const std::string& path);

// kind "cec" (run folder or checkpoint of CEC or of a baseline: config.yaml's method decides) or "ppo" (policy file, or a PPO run folder -> its final
// policy). Errors name the path and the kind. reset_each_episode as eval::EvalConfig's: unset = the
// policy's own rule (CEC keeps its memory, PPO resets its GRU state, a baseline its method's rule);
// a value is honoured by CEC and PPO and refused for a baseline run, naming the key.
std::unique_ptr<eval::EvalPolicy> load_eval_policy(eval::PolicyKind kind, const std::string& path,
                                                   std::optional<bool> reset_each_episode, const std::string& label,
                                                   std::string* resolved_path = nullptr, bool greedy = true,
                                                   uint64_t seed = 0, bool gmm_mode = false);

}  // namespace cec::experiment
