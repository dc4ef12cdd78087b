// Low-dim pass-through: sorted-key concatenation, no learned parameters.
#include "models/low_dim.h"

#include <algorithm>

#include "cec/core/error.h"
#include "models/script_writer.h"

namespace cec::models {

namespace {
void sort_by_key(std::vector<core::ObsSpec>& keys) {
  std::sort(keys.begin(), keys.end(), [](const core::ObsSpec& a, const core::ObsSpec& b) { return a.key < b.key; });
}
}  // namespace

LowDimConcatImpl::LowDimConcatImpl(std::vector<core::ObsSpec> keys) : keys_(std::move(keys)) {
  sort_by_key(keys_);
  for (const auto& k : keys_) {
    check(k.is_low_dim(), "LowDimConcat: key '" + k.key + "' is not 1-D");
    out_dim_ += k.shape[0];
  }
}

torch::Tensor LowDimConcatImpl::forward(const std::map<std::string, torch::Tensor>& obs_bt) {
  std::vector<torch::Tensor> parts;
  for (const auto& k : keys_) {
    const auto it = obs_bt.find(k.key);
    if (it == obs_bt.end()) fail_input("LowDimConcat", "obs['" + k.key + "']", "a [B, T, " + std::to_string(k.shape[0]) + "] tensor", "no such key");
    const auto& x = it->second;
    if (x.dim() != 3 || x.size(2) != k.shape[0])
      fail_input("LowDimConcat", "obs['" + k.key + "']", "shape [B, T, " + std::to_string(k.shape[0]) + "]",
                 c10::str(x.sizes()));
    parts.push_back(x.to(torch::kFloat32));
  }
  check(!parts.empty(), "LowDimConcat: no keys");
  return torch::cat(parts, -1);
}

void low_dim_script(script::Writer& W, int indent, std::vector<core::ObsSpec> keys, const std::string& dict,
                    const std::string& list) {
  sort_by_key(keys);
  for (const auto& k : keys)
    W.line(indent, list + ".append(" + dict + "[" + script::py_str(k.key) + "].to(" + script::code(script::kFloat32) + "))");
}

}  // namespace cec::models
