// Transformer-XL backbone with an explicit key/value memory, as in the public CEC release: its block
// (per block x = LN_pre(x); x += Proj(Attn(LN(x))); x += relu(W2(relu(W1(LN(x)))))), band-diagonal
// causal attention over [memory ++ chunk], `first` resets, learned relative bias, and the release's
// fan-in initialisation (fixed row norms, zero biases). docs/transformer_xl.md.
//
// Output is the residual stream after the last block (no final norm): the post-block
// ReLU, LN, Linear, ReLU, LN of the release belong to the policy (models/cec_policy).
//
// Thread safety: forward(), forward_reference() and step() are safe to call from several threads
// on one module, each thread with its own TxlState (no module state is written; step()'s fp16
// weight copies are built under a mutex and shared read-only, its scratch is per thread). Not
// safe: two threads on one TxlState, or any call while the parameters are being updated (an
// optimiser step on another thread).
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace cec::models {

namespace script {
class Writer;
}  // namespace script

// Hyperparameters of the backbone; defaults are the maze preset of the paper (hidden 256, 4 layers,
// 8 heads, ratio 4, context 500, memory 1000).
struct TransformerXLOptions {
  TORCH_ARG(int64_t, hidden) = 256;
  TORCH_ARG(int64_t, layers) = 4;
  TORCH_ARG(int64_t, heads) = 8;
  TORCH_ARG(int64_t, pointwise_ratio) = 4;
  // Longest chunk one forward call takes in training (the sequence loader's chunk length).
  TORCH_ARG(int64_t, context_len) = 500;
  // As in the release: max_len = memory_size - context_len keys are visible to every query.
  TORCH_ARG(int64_t, memory_size) = 1000;
  // Number of learned basis rows of the relative-position bias (VPT uses 10).
  TORCH_ARG(int64_t, n_rel_basis) = 10;
  // false (release): gradients flow through the memory into earlier chunks of a sequence.
  // true (VPT): the memory returned by forward is detached.
  TORCH_ARG(bool, detach_memory) = false;

 public:
  // Number of keys each query attends to, itself included; also the number of cached steps.
  int64_t max_len() const { return memory_size_ - context_len_; }

  template <class V>
  void fields(V& v) {
    v("hidden", hidden_);
    v("layers", layers_);
    v("heads", heads_);
    v("pointwise_ratio", pointwise_ratio_);
    v("context_len", context_len_);
    v("memory_size", memory_size_);
    v("n_rel_basis", n_rel_basis_);
    v("detach_memory", detach_memory_);
  }
};

// The memory carried between calls: for each layer the projected keys and values of the last
// max_len steps, stored as a ring buffer. Slot s holds the step that is
// ((s - offset) mod max_len) steps after the oldest one, i.e. `offset` is the slot of the oldest
// step. valid_bm[b][s] is false for slots that were never written or that lie before a `first`
// flag; such slots are never attended.
struct TxlState {
  std::vector<torch::Tensor> k_bmd;  // per layer, [B, max_len, hidden], float
  std::vector<torch::Tensor> v_bmd;  // per layer, [B, max_len, hidden], float
  torch::Tensor valid_bm;            // [B, max_len], bool
  int64_t offset = 0;                // ring slot of the oldest cached step (same for all rows)

  int64_t batch() const { return valid_bm.size(0); }
  // A copy whose tensors share no storage with this one (needed before `step` if the caller keeps
  // the old state).
  TxlState clone() const;
};

class TransformerXLImpl : public torch::nn::Module {
 public:
  explicit TransformerXLImpl(TransformerXLOptions options = {});

  // An empty memory (all slots invalid) for `batch` sequences.
  TxlState initial_state(int64_t batch, torch::Device device = torch::kCPU) const;

  // Processes a chunk x_btd [B, T, hidden] (1 <= T <= context_len) after the memory `state`.
  // first_bt [B, T] bool: at a true step, that row forgets everything before the step (memory and
  // earlier steps of the chunk). Returns y_btd [B, T, hidden] and the new memory. Differentiable
  // (also through the memory unless detach_memory); the input state is not modified.
  std::pair<torch::Tensor, TxlState> forward(const torch::Tensor& x_btd, const torch::Tensor& first_bt,
                                             const TxlState& state);

  // Inference fast path for one step, no autograd: x_bd [B, hidden], first_b [B] bool. Updates
  // `state` in place (its tensors are overwritten) and returns y_bd [B, hidden]. By default all in
  // fp32: the same result as forward() with T = 1 up to rounding. Opt-in, with CEC_FAST_KERNELS=1
  // at batch < 8 on a CPU with AVX-512 or AVX2 + F16C, the linear layers read fp16 copies of the
  // weight matrices instead (refreshed automatically when the parameters change), so results then
  // differ by fp16 weight rounding.
  torch::Tensor step(const torch::Tensor& x_bd, const torch::Tensor& first_b, TxlState& state);

  // Reference path for tests: one pass over a whole sequence x_bLd (any length L) from an empty
  // memory, with the dense band mask (each query sees max_len keys ending at itself, cut at `first`
  // flags). Plain LibTorch ops; slow and memory-hungry for long L.
  torch::Tensor forward_reference(const torch::Tensor& x_bLd, const torch::Tensor& first_bL);

  const TransformerXLOptions& options() const { return options_; }

  struct InferenceCache;  // step()'s fp32 weights and their fp16 copies (defined in the .cpp)

 private:
  struct Layer {
    // ln_pre replaces the residual stream at the top of the block (release); ln_attn and ln_mlp
    // normalise the inputs of attention and of the pointwise MLP.
    torch::nn::LayerNorm ln_pre{nullptr}, ln_attn{nullptr}, ln_mlp{nullptr};
    torch::nn::Linear q{nullptr}, k{nullptr}, v{nullptr}, proj{nullptr}, rel{nullptr};
    torch::nn::Linear w1{nullptr}, w2{nullptr};  // w1 has no bias (release)
    torch::Tensor rel_basis_nm;  // [n_rel_basis, max_len]: bias row n at offset d (0 = self)
  };
  TransformerXLOptions options_;
  std::vector<Layer> layers_;
  std::shared_ptr<InferenceCache> inference_;
};
TORCH_MODULE(TransformerXL);

// TorchScript twin of TransformerXLImpl::step (cec/export), in fp32 throughout: the method
//   def <name>(self, x: Tensor, first: Tensor, state: Dict[str, Tensor], inplace: bool)
//       -> Tuple[Tensor, Dict[str, Tensor]]
// x [B, hidden], first [B] bool, state the TxlState as a dictionary ("k_<l>", "v_<l>", "valid",
// "offset" as an int64 scalar tensor); it returns y [B, hidden] and the new state. Unless inplace,
// the state's tensors are copied first (the memory is then a pure input). Weights at `path`.
void transformer_xl_script(script::Writer& W, const TransformerXLOptions& options, const std::string& name,
                           const std::string& path);

}  // namespace cec::models
