// The token model of the return-conditioned baselines: Decision Transformer (R, s, a per step) and
// Agentic Transformer (R, s, a, r, d per step) over the maze observations, on the GPT of gpt.h.
#pragma once
#include <torch/torch.h>

#include <string>
#include <vector>

#include "cec/baselines/rc/gpt.h"
#include "cec/baselines/rc/rc_modes.h"
#include "cec/baselines/trajectory.h"
#include "models/impala_cnn.h"
#include "models/obs_spec.h"
#include "models/policy_kinds.h"
#include "models/symbolic_encoder.h"

namespace cec::baselines::rc {

struct RcModelOptions {
  // Exactly one observation key, the state s_t: an image ([3, H, W] uint8, encoder "impala") or a
  // symbolic view ([C, S, S] uint8, encoder "symbolic"). Taken from the data / env spec.
  std::vector<core::ObsSpec> observations{core::ObsSpec{"rgb", {3, 72, 96}, core::DType::kUInt8}};
  models::EncoderKind encoder = models::EncoderKind::kImpala;  // impala or symbolic
  // The encoder's own options; their out_dim is replaced by `width` (the state embedding).
  models::ImpalaCnnOptions impala;
  models::SymbolicEncoderOptions symbolic;
  int64_t n_actions = 7;
  int64_t width = 256;
  int64_t layers = 4;
  int64_t heads = 8;
  double dropout = 0.1;
  int64_t max_ep_len = 4096;   // rows of the timestep embedding (DT 4096, AT 2400)
  int64_t n_positions = 4096;  // longest token sequence (DT 4096, AT 12000)
  RcTokens tokens = RcTokens::kDt;  // dt: (R, s, a) per step; at: (R, s, a, r, d)

  static RcModelOptions dt() { return RcModelOptions{}; }
  static RcModelOptions at();
  int64_t tokens_per_step() const { return tokens == RcTokens::kAt ? 5 : 3; }
  GptOptions gpt() const;

  template <class V>
  void fields(V& v) {
    v("observations", observations);
    v("encoder", encoder);
    v("impala", impala);
    v("symbolic", symbolic);
    v("n_actions", n_actions);
    v("width", width);
    v("layers", layers);
    v("heads", heads);
    v("dropout", dropout);
    v("max_ep_len", max_ep_len);
    v("n_positions", n_positions);
    v("tokens", tokens);
  }
};

// Throws cec::InputError naming `where` and the key (prefix + field name, e.g. "model.width").
void validate(const RcModelOptions& o, const std::string& where, const std::string& prefix = "model.");

// A batch of step sequences, right-padded: what the model reads. Padded steps may hold any value
// in range (the samplers write zeros); `mask` keeps them out of attention.
struct RcSteps {
  ObsMap obs;               // the state key -> [B, T, ...] uint8
  torch::Tensor returns;    // [B, T] float32: the R token (return-to-go / relabelled target)
  torch::Tensor actions;    // [B, T] int64 in [0, n_actions)
  torch::Tensor rewards;    // [B, T] float32: the r token (tokens "at" only)
  torch::Tensor dones;      // [B, T] int64 0/1: the d token (tokens "at" only)
  torch::Tensor timesteps;  // [B, T] int64 in [0, max_ep_len)
  torch::Tensor mask;       // [B, T] bool: true = a real step

  int64_t batch() const { return actions.size(0); }
  int64_t steps() const { return actions.size(1); }
};

// Embeddings: R and r by Linear(1 -> width), s by the encoder (out_dim = width), a by
// Embedding(n_actions, width), d by Embedding(2, width); each plus the timestep embedding
// Embedding(max_ep_len, width)(t) of its step. The tokens of a step are interleaved in the order
// above, go through a LayerNorm, then the GPT (which adds its constant position vector); the
// action logits Linear(width -> n_actions) are read at each state token (position K*t + 1, K the
// tokens per step).
//
// Initialisation as the release's HF model (its post_init, the sheet's pitfall (c)): every Linear
// and Embedding of this model, the encoder's Linear layers included, is re-initialised to
// N(0, 0.02) with zero biases, overriding the encoders' own (fan-in) init of those layers; the
// encoders' convolutions keep theirs; LayerNorms weight 1 / bias 0; the GPT keeps HF's GPT-2 init.
class RcModelImpl : public torch::nn::Module {
 public:
  explicit RcModelImpl(const RcModelOptions& options);

  // Encoder features of the states: obs key -> [B, T, ...] -> [B, T, width] (no timestep yet).
  torch::Tensor state_features(const ObsMap& obs_bt);
  // The embedding of each token kind at timesteps t_bt [B, N] int64: [B, N, width].
  torch::Tensor embed_returns(const torch::Tensor& returns_bn, const torch::Tensor& t_bn);
  torch::Tensor embed_states(const torch::Tensor& features_bnw, const torch::Tensor& t_bn);
  torch::Tensor embed_actions(const torch::Tensor& actions_bn, const torch::Tensor& t_bn);
  torch::Tensor embed_rewards(const torch::Tensor& rewards_bn, const torch::Tensor& t_bn);
  torch::Tensor embed_dones(const torch::Tensor& dones_bn, const torch::Tensor& t_bn);

  // The interleaved tokens of whole steps, [B, K*T, width], and their key mask [B, K*T] (a step's
  // mask on each of its tokens). features_btw: state_features(steps.obs), computed if undefined.
  std::pair<torch::Tensor, torch::Tensor> step_tokens(const RcSteps& steps, torch::Tensor features_btw = {});
  // Input LayerNorm, then the GPT (see Gpt::forward for the cache and the generator).
  GptOutput transform(const torch::Tensor& tokens_blw, const torch::Tensor& key_mask_bl, const GptCache& past = {},
                      at::Generator* gen = nullptr);
  torch::Tensor action_logits(const torch::Tensor& hidden_bnw);

  // Action logits at every step's state token: [B, T, n_actions]. Inputs are checked (keys,
  // shapes, dtypes, ranges: a timestep >= max_ep_len names `max_ep_len`, a sequence over
  // n_positions tokens names `n_positions`). gen: dropout masks in training mode.
  torch::Tensor forward(const RcSteps& steps, at::Generator* gen = nullptr);

  void check_steps(const RcSteps& steps) const;
  int64_t state_token(int64_t t) const { return options_.tokens_per_step() * t + 1; }
  const std::string& state_key() const { return options_.observations.front().key; }
  const RcModelOptions& options() const { return options_; }

 private:
  RcModelOptions options_;
  models::ImpalaCnn impala_{nullptr};
  models::SymbolicEncoder symbolic_{nullptr};
  torch::nn::Linear embed_return_{nullptr}, embed_reward_{nullptr}, predict_action_{nullptr};
  torch::nn::Embedding embed_action_{nullptr}, embed_done_{nullptr}, embed_timestep_{nullptr};
  torch::nn::LayerNorm embed_ln_{nullptr};
  Gpt gpt_{nullptr};
};
TORCH_MODULE(RcModel);

// Section 1's loss: sum_{b,t} m_bt CE(logits_bt, a_bt) / sum m (0 when the mask is empty).
torch::Tensor masked_action_loss(const torch::Tensor& logits_bta, const torch::Tensor& actions_bt,
                                 const torch::Tensor& mask_bt);
// Share of masked steps whose argmax is the recorded action (0 when the mask is empty).
double masked_accuracy(const torch::Tensor& logits_bta, const torch::Tensor& actions_bt, const torch::Tensor& mask_bt);

}  // namespace cec::baselines::rc
