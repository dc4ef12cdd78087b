// TorchScript export of a trained CecPolicy (docs/export.md): a torch::jit::Module
// built in C++ that holds the policy's parameters and buffers as attributes and defines its
// one-step inference in TorchScript source, with the memory as explicit tensors and the
// observation/action specs, preset and options stored as metadata. Loadable by torch::jit::load
// (C++) and torch.jit.load (Python); no Python is involved in producing it.
#pragma once
#include <torch/script.h>
#include <torch/torch.h>

#include <string>
#include <vector>

#include "models/cec_policy.h"

namespace cec::exporting {

// Version of the exported module's interface (methods, state keys, metadata); bumped when any of
// them changes incompatibly.
inline constexpr int64_t kFormatVersion = 1;
// The name of the metadata JSON inside the archive (module.save extra files).
inline constexpr const char* kMetadataFile = "cec_metadata.json";

struct ExportOptions {
  // Recorded as metadata; empty: "maze" for the categorical head, "manip" for the GMM head.
  std::string preset;
  // Free text recorded as metadata (for example the checkpoint the weights came from).
  std::string source;
};

// Builds the module. The weights are copied (later training does not change the export); the
// module always runs the policy's evaluation semantics (centre crops, BatchNorm running
// statistics), whatever the mode of `policy`. Methods (TorchScript, B = batch):
//   initial_state(batch: int) -> Dict[str, Tensor]                    empty memory
//   forward(obs: Dict[str, Tensor], prev_action: Optional[Tensor], first: Tensor,
//           state: Dict[str, Tensor]) -> Tuple[Tensor, Dict[str, Tensor]]   action, new state
//   distribution(obs, prev_action, first, state) -> Tuple[Dict[str, Tensor], Dict[str, Tensor]]
//   action_of(params: Dict[str, Tensor]) -> Tensor                     deterministic action
//   step_inplace(obs, prev_action, first, state) -> like forward, but writes the new step into
//           the state's own tensors instead of copying the memory (as the native act())
// state keys: "k_<l>", "v_<l>" [B, max_len, hidden] float32 per layer (ring buffers), "valid"
// [B, max_len] bool, "offset" int64 scalar (ring slot of the oldest step), exactly as TxlState.
// forward/distribution never modify their inputs; step_inplace modifies `state`.
torch::jit::Module export_policy(models::CecPolicyImpl& policy, const ExportOptions& options = {});

// The metadata JSON of an exported module (also stored in the archive as kMetadataFile).
std::string metadata_json(const torch::jit::Module& module);

// module.save with the metadata JSON as an extra file, written through core::atomic_write_text
// (a temporary file, fsync, rename, fsync of the folder): a crash leaves the old file or the new one.
void save_exported(const torch::jit::Module& module, const std::string& path);

// torch::jit::load plus the metadata file; errors name the path and what is missing.
torch::jit::Module load_exported(const std::string& path, std::string* metadata = nullptr);

// TxlState <-> the exported state dictionary (for tests and tools mixing both paths).
c10::Dict<std::string, torch::Tensor> to_state_dict(const models::TxlState& state);
models::TxlState from_state_dict(const c10::Dict<std::string, torch::Tensor>& state);

// The TorchScript source export_policy() defines (for documentation and debugging).
std::string policy_source(models::CecPolicyImpl& policy);

}  // namespace cec::exporting
