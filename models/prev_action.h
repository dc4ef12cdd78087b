// Previous-action input of the maze policies: a learned embedding of the discrete action taken at
// the previous step, with one extra row for "no previous action" (index -1, cec/data/batch.h).
#pragma once
#include <torch/torch.h>

namespace cec::models {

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

}  // namespace cec::models
