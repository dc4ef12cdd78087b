// Loads a trained policy for evaluation and export from what the other commands write: a training
// run of `cec train` (its folder or one of its checkpoints, with the run's config.yaml: CEC or any
// registered method) or a PPO policy file.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cec/baselines/algorithm.h"
#include "cec/eval/eval_modes.h"
#include "cec/eval/eval_policy.h"
#include "models/cec_policy.h"

namespace cec::experiment {

// A training run of `cec train`, of any method: the one loader of run folders, used by `cec eval`,
// `cec export` and the experiment runner. config.yaml's `method` decides what is built: CEC's
// policy, or the registered method's Algorithm (baselines/method_registry.h) with its checkpoint.
struct RunFiles {
  std::string run_dir;
  std::string checkpoint;  // a folder's newest checkpoint, or the checkpoint given
  std::string config;      // <run_dir>/config.yaml
  std::string method;      // its method (cec when absent)
};
struct TrainedRun {
  RunFiles files;
  std::optional<models::CecPolicy> cec;            // method cec
  std::unique_ptr<baselines::Algorithm> baseline;  // any other (registered) method
};
// A run folder -> its newest checkpoint; a checkpoint file -> itself; reads config.yaml's method
// only. Errors name the path: no such path, no checkpoint, no config.yaml beside checkpoints/.
RunFiles find_run(const std::string& run_or_checkpoint);
// The run's model from its checkpoint. Errors name the file: a method this binary has not
// registered, a checkpoint that does not match the configured networks.
TrainedRun load_run(const RunFiles& files);
inline TrainedRun load_run(const std::string& run_or_checkpoint) { return load_run(find_run(run_or_checkpoint)); }

// A CEC run folder -> its newest checkpoint; a checkpoint file -> itself. The policy options come
// from <run>/config.yaml. Errors name the path.
models::CecPolicy load_cec_policy(const std::string& run_or_checkpoint, std::string* checkpoint_used = nullptr);

// A baseline's training run (config.yaml with method dt, at, bc_rnn, bcq or cql) or one of its
// checkpoints -> the trained method (its networks and kept statistics). Errors name the path.
std::unique_ptr<baselines::Algorithm> load_baseline_algorithm(const std::string& run_or_checkpoint,
                                                              std::string* checkpoint_used = nullptr);


// How a policy is evaluated (cec eval's and the runner's settings).
struct PolicySettings {
  // Unset: the policy's own memory rule (CEC keeps its memory, PPO resets its GRU state, a baseline
  // its method's rule). A value is honoured by CEC and PPO and refused for a method with its own
  // rule (the baselines), naming the key.
  std::optional<bool> reset_each_episode;
  std::string name;  // the policy's label in tables
  bool greedy = true;
  uint64_t seed = 0;
  bool gmm_mode = false;
};

// Where an evaluation's policy comes from, one entry per eval::PolicyKind: `trained`, a training
// run of any trained method (methods.h, through load_run), and `ppo`, the RL oracle's policy file
// (or a PPO run folder -> its policy_final.pt).
struct PolicySource {
  eval::PolicyKind kind;
  // The file `path` names; reads no weights, the same input errors as loading.
  std::function<std::string(const std::string& path)> resolve;
  // The policy from `path`; *resolved_path (when given) receives the file read.
  std::function<std::unique_ptr<eval::EvalPolicy>(const std::string& path, const PolicySettings& settings,
                                                  std::string* resolved_path)>
      load;
};
const std::vector<PolicySource>& policy_sources();
const PolicySource& policy_source(eval::PolicyKind kind);

// The file load_eval_policy(kind, path) reads: a CEC or baseline run folder's newest checkpoint,
// a checkpoint file itself, a PPO run folder's policy_final.pt or a policy file. Reads no weights;
// the same input errors as loading.
std::string resolve_policy_file(eval::PolicyKind kind, const std::string& path);

// kind "trained" (a training run of any method, load_run) or "ppo" (policy file, or a PPO run folder
// -> its final policy). Errors name the path and the kind. reset_each_episode as eval::EvalConfig's: unset = the
// policy's own rule (CEC keeps its memory, PPO resets its GRU state, a baseline its method's rule);
// a value is honoured by CEC and PPO and refused for a baseline run, naming the key.
std::unique_ptr<eval::EvalPolicy> load_eval_policy(eval::PolicyKind kind, const std::string& path,
                                                   std::optional<bool> reset_each_episode, const std::string& label,
                                                   std::string* resolved_path = nullptr, bool greedy = true,
                                                   uint64_t seed = 0, bool gmm_mode = false);

}  // namespace cec::experiment
