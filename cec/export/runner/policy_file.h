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

}  // namespace cec::runner
