// The GPT-2 causal Transformer of the return-conditioned baselines (DT, AT), as HF's GPT2Model with
// Decision Transformer's settings, over already-embedded tokens, with an explicit KV cache.
#pragma once
#include <torch/torch.h>

#include <vector>

namespace cec::baselines::rc {

// HF GPT2Config as the releases use it (hidden 256, n_layer 4, n_head 8, activation "relu",
// dropout 0.1 for embeddings / attention / residuals, layer_norm_epsilon 1e-5).
struct GptOptions {
  int64_t width = 256;
  int64_t layers = 4;
  int64_t heads = 8;
  double dropout = 0.1;
  // Longest token sequence (cache included) the model accepts: HF's causal-mask buffer size.
  int64_t n_positions = 4096;
  double ln_eps = 1e-5;
};

// Keys and values of the tokens fed so far, per layer: explicit state, passed in and returned.
struct GptCache {
  std::vector<torch::Tensor> keys_bhpk, values_bhpk;  // per layer [B, heads, P, width / heads]
  torch::Tensor key_mask_bp;                          // [B, P] bool, true = a real token

  int64_t length() const { return key_mask_bp.defined() ? key_mask_bp.size(1) : 0; }
  bool empty() const { return length() == 0; }
  // The cache without its first n tokens (n <= length()).
  GptCache drop_front(int64_t n) const;
  // The parts' tokens one after the other (same batch); empty parts are skipped.
  static GptCache concat(const std::vector<GptCache>& parts);
};

struct GptOutput {
  torch::Tensor hidden_blw;  // [B, L, width] after the final LayerNorm
  GptCache cache;            // the input cache followed by the L new tokens
};

// Pre-LN blocks: x + drop(proj(attn(LN(x)))), then x + drop(fc2(relu(fc1(LN(x))))), final LN.
// HF's wpe with all-zero position ids adds one learned vector to every token; only that row is
// ever read, so it is held as a single [width] parameter (`wpe0`) instead of n_positions rows.
// Initialisation as HF's GPT2 _init_weights: Linear weights and wpe0 N(0, 0.02), biases 0, LN
// weight 1 / bias 0, and each block's two output projections N(0, 0.02 / sqrt(2 * layers)).
class GptImpl : public torch::nn::Module {
 public:
  explicit GptImpl(const GptOptions& options = {});

  // x_blw [B, L, width] new tokens (already embedded); key_mask_bl [B, L] bool (true = real);
  // past: the cache of the earlier tokens (empty for a full forward). Token i of x attends to
  // every real cached token and to the real new tokens j <= i (a padded token that sees no real
  // key averages the keys up to itself, as HF's finite mask does). A token sequence longer than
  // n_positions (past + L) is a cec::InputError naming `n_positions`. In training mode with
  // dropout > 0 the dropout masks are drawn from `gen` (required then; torch's global generator
  // is never used).
  GptOutput forward(const torch::Tensor& x_blw, const torch::Tensor& key_mask_bl, const GptCache& past = {},
                    at::Generator* gen = nullptr);

  const GptOptions& options() const { return options_; }

 private:
  struct Block {
    torch::nn::LayerNorm ln1{nullptr}, ln2{nullptr};
    torch::nn::Linear qkv{nullptr}, attn_proj{nullptr}, fc1{nullptr}, fc2{nullptr};
  };
  torch::Tensor drop(const torch::Tensor& x, at::Generator* gen) const;

  GptOptions options_;
  torch::Tensor wpe0_w_;
  std::vector<Block> blocks_;
  torch::nn::LayerNorm ln_f_{nullptr};
};
TORCH_MODULE(Gpt);

}  // namespace cec::baselines::rc
