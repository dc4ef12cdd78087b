// Previous-action embedding: n_actions + 1 rows, the last one for "no previous action".
#include "models/prev_action.h"

#include "cec/core/error.h"
#include "models/script_writer.h"

namespace cec::models {

PrevActionEmbeddingImpl::PrevActionEmbeddingImpl(const PrevActionOptions& options) : options_(options) {
  check(options_.n_actions() >= 1 && options_.dim() >= 1, "PrevActionEmbedding: n_actions and dim must be >= 1");
  table_ = register_module("table", torch::nn::Embedding(options_.n_actions() + 1, options_.dim()));
}

torch::Tensor PrevActionEmbeddingImpl::forward(const torch::Tensor& prev_bt) {
  if (prev_bt.scalar_type() != torch::kLong)
    fail_input("PrevActionEmbedding", "prev_actions", "int64",
               std::string(c10::toString(prev_bt.scalar_type())));
  if (prev_bt.numel() > 0) {
    const int64_t lo = prev_bt.min().item<int64_t>(), hi = prev_bt.max().item<int64_t>();
    if (lo < -1 || hi >= options_.n_actions())
      fail_input("PrevActionEmbedding", "prev_actions",
                 "values in [-1, " + std::to_string(options_.n_actions()) + ") (-1 = no previous action)",
                 "range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  const auto idx = torch::where(prev_bt < 0, torch::full_like(prev_bt, options_.n_actions()), prev_bt);
  return table_->forward(idx);
}

std::string prev_action_script(script::Writer& W, const PrevActionOptions& options, int indent, const std::string& prev,
                               const std::string& path) {
  W.line(indent, "idx = torch.where(" + prev + " < 0, torch.full_like(" + prev + ", " +
                     std::to_string(options.n_actions()) + "), " + prev + ")");
  return "torch.embedding(" + W.w(path + ".table.weight") + ", idx)";
}

}  // namespace cec::models
