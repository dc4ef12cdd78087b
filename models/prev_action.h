// Previous-action input of the maze policies: a learned embedding of the discrete action taken at
// the previous step, with one extra row for "no previous action" (index -1, cec/data/batch.h).
#pragma once
#include <torch/torch.h>

#include <string>

namespace cec::models {

namespace script {
class Writer;
}  // namespace script

struct PrevActionOptions {
  PrevActionOptions(int64_t n_actions = 7) : n_actions_(n_actions) {}
  TORCH_ARG(int64_t, n_actions);
  TORCH_ARG(int64_t, dim) = 16;  // paper 16; the public release uses 32

 public:
  // n_actions comes from the action head, so only the width is a config key.
  template <class V>
  void fields(V& v) {
    v("dim", dim_);
  }
};

class PrevActionEmbeddingImpl : public torch::nn::Module {
 public:
  explicit PrevActionEmbeddingImpl(const PrevActionOptions& options);

  // prev_bt [B, T] int64 in [-1, n_actions) -> [B, T, dim]; -1 selects row n_actions. Any other
  // value is an input error.
  torch::Tensor forward(const torch::Tensor& prev_bt);

  const PrevActionOptions& options() const { return options_; }
  torch::nn::Embedding table() const { return table_; }

 private:
  PrevActionOptions options_;
  torch::nn::Embedding table_{nullptr};
};
TORCH_MODULE(PrevActionEmbedding);

// TorchScript twin of PrevActionEmbeddingImpl::forward (cec/export), inputs assumed in range: the
// line `idx = ...` (at `indent`) for the int64 expression `prev`, and the returned expression of
// the embedding rows; the module's weights at `path`.
std::string prev_action_script(script::Writer& W, const PrevActionOptions& options, int indent, const std::string& prev,
                               const std::string& path);

}  // namespace cec::models
