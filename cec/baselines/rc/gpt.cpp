// GPT-2 blocks with a KV cache: the cached keys/values of earlier tokens are concatenated in front
// of the new ones, so feeding tokens a few at a time gives the outputs of one full forward.
#include "cec/baselines/rc/gpt.h"

#include <cmath>
#include <limits>

#include "cec/core/error.h"

namespace cec::baselines::rc {

GptCache GptCache::drop_front(int64_t n) const {
  check(n >= 0 && n <= length(), "GptCache::drop_front: n outside [0, length]");
  if (n == 0) return *this;
  GptCache out;
  for (size_t l = 0; l < keys_bhpk.size(); ++l) {
    out.keys_bhpk.push_back(keys_bhpk[l].slice(2, n));
    out.values_bhpk.push_back(values_bhpk[l].slice(2, n));
  }
  out.key_mask_bp = key_mask_bp.slice(1, n);
  return out;
}

GptCache GptCache::concat(const std::vector<GptCache>& parts) {
  std::vector<const GptCache*> kept;
  for (const auto& p : parts)
    if (!p.empty()) kept.push_back(&p);
  if (kept.empty()) return {};
  if (kept.size() == 1) return *kept.front();
  GptCache out;
  const size_t layers = kept.front()->keys_bhpk.size();
  for (size_t l = 0; l < layers; ++l) {
    std::vector<torch::Tensor> k, v;
    for (const auto* p : kept) {
      k.push_back(p->keys_bhpk[l]);
      v.push_back(p->values_bhpk[l]);
    }
    out.keys_bhpk.push_back(torch::cat(k, 2));
    out.values_bhpk.push_back(torch::cat(v, 2));
  }
  std::vector<torch::Tensor> m;
  for (const auto* p : kept) m.push_back(p->key_mask_bp);
  out.key_mask_bp = torch::cat(m, 1);
  return out;
}

GptImpl::GptImpl(const GptOptions& options) : options_(options) {
  check(options_.width >= 1 && options_.layers >= 1 && options_.heads >= 1 && options_.width % options_.heads == 0,
        "Gpt: width must be a positive multiple of heads, layers >= 1");
  check(options_.dropout >= 0 && options_.dropout < 1, "Gpt: dropout must be in [0, 1)");
  check(options_.n_positions >= 1, "Gpt: n_positions must be >= 1");
  const int64_t w = options_.width;
  auto ln = [&] { return torch::nn::LayerNorm(torch::nn::LayerNormOptions({w}).eps(options_.ln_eps)); };
  wpe0_w_ = register_parameter("wpe0", torch::zeros({w}));
  for (int64_t l = 0; l < options_.layers; ++l) {
    const std::string n = "block" + std::to_string(l) + "_";
    Block b;
    b.ln1 = register_module(n + "ln1", ln());
    b.qkv = register_module(n + "qkv", torch::nn::Linear(w, 3 * w));
    b.attn_proj = register_module(n + "attn_proj", torch::nn::Linear(w, w));
    b.ln2 = register_module(n + "ln2", ln());
    b.fc1 = register_module(n + "fc1", torch::nn::Linear(w, 4 * w));
    b.fc2 = register_module(n + "fc2", torch::nn::Linear(4 * w, w));
    blocks_.push_back(b);
  }
  ln_f_ = register_module("ln_f", ln());

  torch::NoGradGuard no_grad;
  const double std = 0.02;
  const double proj_std = std / std::sqrt(2.0 * static_cast<double>(options_.layers));
  wpe0_w_.normal_(0.0, std);
  for (auto& b : blocks_) {
    for (auto* lin : {&b.qkv, &b.fc1}) {
      (*lin)->weight.normal_(0.0, std);
      (*lin)->bias.zero_();
    }
    // HF scales the residual-branch outputs (the c_proj weights) by 1/sqrt(2 * n_layer).
    for (auto* lin : {&b.attn_proj, &b.fc2}) {
      (*lin)->weight.normal_(0.0, proj_std);
      (*lin)->bias.zero_();
    }
  }
  // LayerNorms already start at weight 1, bias 0 (HF's values).
}

torch::Tensor GptImpl::drop(const torch::Tensor& x, at::Generator* gen) const {
  const double p = options_.dropout;
  if (!is_training() || p == 0.0) return x;
  check(gen != nullptr, "Gpt::forward: training with dropout needs a generator");
  const auto keep = torch::empty_like(x).bernoulli_(1.0 - p, *gen);
  return x * keep / (1.0 - p);
}

GptOutput GptImpl::forward(const torch::Tensor& x_blw, const torch::Tensor& key_mask_bl, const GptCache& past,
                           at::Generator* gen) {
  const int64_t w = options_.width, nh = options_.heads, hd = w / nh;
  if (!x_blw.defined() || x_blw.dim() != 3 || x_blw.size(2) != w)
    fail_input("Gpt::forward", "tokens", "[B, L, " + std::to_string(w) + "]",
               x_blw.defined() ? c10::str(x_blw.sizes()) : "undefined");
  const int64_t B = x_blw.size(0), L = x_blw.size(1), P = past.length();
  if (!key_mask_bl.defined() || key_mask_bl.sizes() != torch::IntArrayRef({B, L}) ||
      key_mask_bl.scalar_type() != torch::kBool)
    fail_input("Gpt::forward", "key_mask", "[" + std::to_string(B) + ", " + std::to_string(L) + "] bool",
               key_mask_bl.defined() ? c10::str(key_mask_bl.sizes()) + " " + c10::toString(key_mask_bl.scalar_type())
                                     : "undefined");
  if (P + L > options_.n_positions)
    fail_input("Gpt::forward", "n_positions",
               "at most " + std::to_string(options_.n_positions) + " tokens (cache + new)",
               std::to_string(P + L) + " tokens");
  if (P > 0)
    check(past.key_mask_bp.size(0) == B && static_cast<int64_t>(past.keys_bhpk.size()) == options_.layers,
          "Gpt::forward: the cache does not match the batch or the layer count");

  const auto key_mask_bp = P > 0 ? torch::cat({past.key_mask_bp, key_mask_bl}, 1) : key_mask_bl;
  // Query i (absolute position P + i) sees key j when j <= P + i and key j is real.
  const auto q_pos_l1 = torch::arange(P, P + L, torch::kLong).view({L, 1});
  const auto k_pos_1p = torch::arange(0, P + L, torch::kLong).view({1, P + L});
  const auto causal_11lp = (k_pos_1p <= q_pos_l1).view({1, 1, L, P + L});
  const auto key_b11p = key_mask_bp.view({B, 1, 1, P + L});
  const float lowest = std::numeric_limits<float>::lowest();
  const double scale = 1.0 / std::sqrt(static_cast<double>(hd));

  GptOutput out;
  out.cache.key_mask_bp = key_mask_bp;
  auto x = drop(x_blw + wpe0_w_, gen);
  for (size_t l = 0; l < blocks_.size(); ++l) {
    auto& b = blocks_[l];
    const auto qkv_blw = b.qkv->forward(b.ln1->forward(x)).chunk(3, -1);
    auto heads = [&](const torch::Tensor& t) { return t.view({B, L, nh, hd}).transpose(1, 2); };
    const auto q_bhlk = heads(qkv_blw[0]);
    auto k_bhpk = heads(qkv_blw[1]), v_bhpk = heads(qkv_blw[2]);
    if (P > 0) {
      k_bhpk = torch::cat({past.keys_bhpk[l], k_bhpk}, 2);
      v_bhpk = torch::cat({past.values_bhpk[l], v_bhpk}, 2);
    }
    out.cache.keys_bhpk.push_back(k_bhpk);
    out.cache.values_bhpk.push_back(v_bhpk);
    // As HF: padded keys get a finite floor and future keys -inf, so a padded query that sees no
    // real key averages the keys up to itself (no NaN), the same in full and incremental runs.
    const auto scores_bhlp = torch::matmul(q_bhlk, k_bhpk.transpose(2, 3))
                                 .mul(scale)
                                 .masked_fill(~key_b11p, lowest)
                                 .masked_fill(~causal_11lp, -std::numeric_limits<float>::infinity());
    const auto attn_bhlp = drop(torch::softmax(scores_bhlp, -1), gen);
    const auto y_blw = torch::matmul(attn_bhlp, v_bhpk).transpose(1, 2).reshape({B, L, w});
    x = x + drop(b.attn_proj->forward(y_blw), gen);
    x = x + drop(b.fc2->forward(torch::relu(b.fc1->forward(b.ln2->forward(x)))), gen);
  }
  out.hidden_blw = ln_f_->forward(x);
  return out;
}

}  // namespace cec::baselines::rc
