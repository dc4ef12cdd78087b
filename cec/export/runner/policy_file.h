// Reading a file written by `cec export` in cec-run-policy (and its fuzz target): the TorchScript
// module and what it says about itself. Every failure, from LibTorch's loader included, is a
// cec::InputError naming the file and the attribute; the spec's values are checked (types, equal
// lengths, known dtypes, sizes capped) before anything is built from them.
#pragma once
#include <torch/script.h>

#include <cstdint>
#include <string>
#include <vector>

namespace cec::runner {

// What the module says about itself (attributes written by cec/export/policy_export).
struct PolicySpec {
  std::vector<std::string> keys, dtypes;
  std::vector<std::vector<int64_t>> shapes;
  bool discrete = true, uses_prev_action = false;
  int64_t n_actions = 0, action_dim = 0;
  std::string preset;
  std::string method = "cec";  // or the baseline's: dt, at, bc_rnn, bcq, cql
  bool baseline = false;       // forward(obs, reward, episode_start, first, state)
};

struct LoadedPolicy {
  torch::jit::Module module;
  PolicySpec spec;
};

// Loads PATH (a regular file) on the CPU in eval mode and reads its spec.
LoadedPolicy load_policy_file(const std::string& path);

// The spec of a loaded module, checked; errors name `path`.
PolicySpec read_spec(const torch::jit::Module& m, const std::string& path);

// Runs a method of the module, turning LibTorch's errors (a corrupt or foreign program) into an
// input error naming the file and the method.
c10::IValue call_method(torch::jit::Module& m, const std::string& path, const std::string& method,
                        std::vector<c10::IValue> inputs);

// One policy step on B = 1 in the module's interface: CEC policies take (obs, previous action or
// None, first, state), baselines (obs, reward of the previous action, episode start, first, state).
// The state starts from initial_state(1). A forward that does not return (action tensor, state) is
// a corrupt or foreign file: an input error naming it, not LibTorch's internal assertion.
struct Stepper {
  Stepper(torch::jit::Module& module, const PolicySpec& spec, std::string path);
  torch::Tensor step(const c10::Dict<std::string, torch::Tensor>& obs);

  torch::jit::Module& module;
  std::string path;
  bool uses_prev, baseline;
  c10::IValue state;
  torch::Tensor prev = torch::full({1}, -1, torch::kInt64);  // the previous action (-1: none)
  bool first = true;
  // Baselines: the reward of the previous action and whether this step starts an episode.
  float reward = 0.0f;
  bool episode_start = true;
};

}  // namespace cec::runner
