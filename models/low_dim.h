// Low-dimensional observations (robot proprioception) enter the policy unencoded: the keys are
// concatenated raw in sorted key order (robomimic's convention), as float32.
#pragma once
#include <torch/torch.h>

#include <map>
#include <string>
#include <vector>

#include "models/obs_spec.h"

namespace cec::models {

namespace script {
class Writer;
}  // namespace script

class LowDimConcatImpl : public torch::nn::Module {
 public:
  // keys: 1-D observation specs, in any order; they are sorted by key here.
  explicit LowDimConcatImpl(std::vector<core::ObsSpec> keys);

  // obs_bt: key -> [B, T, dim] (any real dtype) -> [B, T, out_dim()] float32, keys in sorted order.
  torch::Tensor forward(const std::map<std::string, torch::Tensor>& obs_bt);

  int64_t out_dim() const { return out_dim_; }
  const std::vector<core::ObsSpec>& keys() const { return keys_; }

 private:
  std::vector<core::ObsSpec> keys_;
  int64_t out_dim_ = 0;
};
TORCH_MODULE(LowDimConcat);

// TorchScript twin of LowDimConcatImpl::forward (cec/export): lines (at `indent`) that append each
// key of the Dict[str, Tensor] variable `dict` as float32, in sorted key order, to the
// List[Tensor] variable `list`.
void low_dim_script(script::Writer& W, int indent, std::vector<core::ObsSpec> keys, const std::string& dict,
                    const std::string& list);

}  // namespace cec::models
