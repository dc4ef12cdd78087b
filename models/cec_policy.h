// The CEC policy: per-key observation encoders -> [previous-action embedding] -> Linear to the
// model width -> Transformer-XL with explicit memory -> ReLU, LN, Linear, ReLU, LN (release) ->
// categorical or Gaussian-mixture action head.
#pragma once
#include <torch/torch.h>

#include <map>
#include <string>
#include <vector>

#include "cec/core/rng.h"
#include "models/categorical_head.h"
#include "models/gmm_head.h"
#include "models/head_params.h"
#include "models/impala_cnn.h"
#include "models/low_dim.h"
#include "models/obs_spec.h"
#include "models/policy_kinds.h"
#include "models/prev_action.h"
#include "models/resnet_spatial_softmax.h"
#include "models/symbolic_encoder.h"
#include "models/transformer_xl.h"

namespace cec::models {

// CEC's method name: `method:` of a training config (the default) and its runs' config.yaml, the
// `method` attribute of its TorchScript export. The one spelling (train::kCecMethod is this).
inline constexpr const char* kCecMethod = "cec";

namespace script {
class Writer;
}  // namespace script

// Which observation goes where: every 3-D key of `observations` (an image or a symbolic view, CHW)
// gets its own encoder of type `encoder`; every 1-D key is concatenated raw (sorted by key).
// Image features come first (sorted by key), then low-dim, then the previous-action embedding.
struct CecPolicyOptions {
  TORCH_ARG(std::vector<core::ObsSpec>, observations) =
      std::vector<core::ObsSpec>{core::ObsSpec{"rgb", {3, 72, 96}, core::DType::kUInt8}};
  // "impala" (maze RGB), "symbolic" (maze symbolic view) or "manip" (ResNet-18 + spatial softmax
  // per camera).
  TORCH_ARG(EncoderKind, encoder) = EncoderKind::kImpala;
  TORCH_ARG(ImpalaCnnOptions, impala) = ImpalaCnnOptions{};
  TORCH_ARG(SymbolicEncoderOptions, symbolic) = SymbolicEncoderOptions{};
  TORCH_ARG(ResNetSpatialSoftmaxOptions, camera) = ResNetSpatialSoftmaxOptions{};
  // Previous-action input (maze: on, 16-dim; manipulation: off). Needs the categorical head.
  TORCH_ARG(bool, use_prev_action) = true;
  TORCH_ARG(PrevActionOptions, prev_action) = PrevActionOptions{};
  TORCH_ARG(TransformerXLOptions, txl) = TransformerXLOptions{};
  // "categorical" (discrete actions) or "gmm" (continuous actions in [-1, 1]).
  TORCH_ARG(HeadKind, head) = HeadKind::kCategorical;
  TORCH_ARG(CategoricalHeadOptions, categorical) = CategoricalHeadOptions{};
  TORCH_ARG(GmmHeadOptions, gmm) = GmmHeadOptions{};

 public:
  // Goal Maze preset (paper appendix): 256/4/8/4, context 500, memory 1000, IMPALA CNN on "rgb"
  // 3x72x96, 16-dim previous action, categorical head over 7 actions.
  static CecPolicyOptions maze();
  // RoboMimic preset: 400/2/8/4, context 200, memory 400, ResNet-18 + spatial softmax on
  // agentview_image and robot0_eye_in_hand_image (3x84x84), low-dim robot0_eef_pos (3),
  // robot0_eef_quat (4), robot0_gripper_qpos (2); no previous action; 7-D GMM head.
  static CecPolicyOptions manip();

  ActionSpec action_spec() const;

  template <class V>
  void fields(V& v) {
    v("observations", observations_);
    v("encoder", encoder_);
    v("impala", impala_);
    v("symbolic", symbolic_);
    v("camera", camera_);
    v("use_prev_action", use_prev_action_);
    v("prev_action", prev_action_);
    v("txl", txl_);
    v("head", head_);
    v("categorical", categorical_);
    v("gmm", gmm_);
  }
};

// Everything that crosses calls; passed in and returned, never kept inside the module.
struct PolicyState {
  TxlState txl;
  int64_t batch() const { return txl.batch(); }
  PolicyState clone() const { return {txl.clone()}; }
};

struct PolicyOutput {
  HeadParams params;  // leading dims [B, T]
  PolicyState state;
};

// Observation key -> [B, T, ...per-step shape] (forward) or [B, ...per-step shape] (act).
using ObsMap = std::map<std::string, torch::Tensor>;

class CecPolicyImpl : public torch::nn::Module {
 public:
  // Validates the options (unknown encoder/head names, missing keys, a previous action without a
  // discrete head) and throws cec::InputError naming the option.
  explicit CecPolicyImpl(CecPolicyOptions options = CecPolicyOptions::maze());

  PolicyState initial_state(int64_t batch, torch::Device device = torch::kCPU) const;

  // One chunk of T <= context_len steps. obs_bt holds every key of the observation spec (extra
  // keys are ignored) as [B, T, ...] in the spec's dtype; prev_actions_bt [B, T] int64 with -1 for
  // "none" (ignored, may be undefined, when use_prev_action is off); first_bt [B, T] bool.
  // rng draws the camera encoder's random crops and is required in training mode for "manip".
  // Wrong keys, shapes or dtypes are cec::InputError naming the key.
  PolicyOutput forward(const ObsMap& obs_bt, const torch::Tensor& prev_actions_bt, const torch::Tensor& first_bt,
                       const PolicyState& state, core::Rng* rng = nullptr);

  // log pi(a_t | ...) per step, [B, T]; actions [B, T] int64 or [B, T, A] float.
  torch::Tensor log_prob(const HeadParams& params, const torch::Tensor& actions) const;
  // Negative log-likelihood summed over the steps where mask_bt [B, T] is true (the training loss
  // divides the sum over a batch's chunks by its valid steps). A masked-out step may hold any action.
  torch::Tensor nll_sum(const HeadParams& params, const torch::Tensor& actions, const torch::Tensor& mask_bt) const;

  // One evaluation step for B parallel runs, without autograd: obs_b key -> [B, ...], prev_action_b
  // [B] int64 (-1 = none), first_b [B] bool (true at the start of a run only: the memory is kept
  // across episodes). Updates `state` in place (Transformer-XL's fast step path). deterministic:
  // argmax (categorical) or low-noise evaluation (GMM, uses rng); otherwise a full sample (rng
  // required). Returns [B] int64 or [B, A] float. Crops follow the module's train/eval mode, so
  // call eval() first.
  torch::Tensor act(const ObsMap& obs_b, const torch::Tensor& prev_action_b, const torch::Tensor& first_b,
                    PolicyState& state, bool deterministic, core::Rng* rng = nullptr);
  // The head's action for `params` (any leading dims): what act() returns after step(). Same
  // deterministic / rng rules as act().
  torch::Tensor sample(const HeadParams& params, bool deterministic, core::Rng* rng) const;
  // The exported policy's action (docs/export.md): argmax (categorical) or the mean of the most
  // likely mode (GMM); no randomness.
  torch::Tensor most_likely_action(const HeadParams& params) const;
  // The distribution act() draws from (leading dim [B]), for callers that need probabilities.
  // Same inputs and in-place memory update as act().
  HeadParams step(const ObsMap& obs_b, const torch::Tensor& prev_action_b, const torch::Tensor& first_b,
                  PolicyState& state, core::Rng* rng = nullptr);

  const std::vector<core::ObsSpec>& observation_spec() const { return options_.observations(); }
  ActionSpec action_spec() const { return options_.action_spec(); }
  // Width of the concatenated encoder (+ previous-action) features before the input projection.
  int64_t feature_dim() const { return feature_dim_; }
  const CecPolicyOptions& options() const { return options_; }
  TransformerXL transformer() const { return txl_; }

 private:
  void check_inputs(const ObsMap& obs, const torch::Tensor& prev, const torch::Tensor& first, int64_t lead_dims) const;
  torch::Tensor encode(const ObsMap& obs_bt, const torch::Tensor& prev_actions_bt, core::Rng* rng);
  HeadParams decode(const torch::Tensor& y);

  CecPolicyOptions options_;
  std::vector<std::string> image_keys_;  // sorted; one encoder each, of the configured type only
  std::vector<ImpalaCnn> impalas_;
  std::vector<SymbolicEncoder> symbolics_;
  std::vector<ResNetSpatialSoftmax> cameras_;
  LowDimConcat low_dim_{nullptr};
  PrevActionEmbedding prev_action_{nullptr};
  torch::nn::Linear in_proj_{nullptr};
  TransformerXL txl_{nullptr};
  torch::nn::LayerNorm post_ln0_{nullptr}, post_ln1_{nullptr};
  torch::nn::Linear post_linear_{nullptr};
  CategoricalHead categorical_{nullptr};
  GmmHead gmm_{nullptr};
  int64_t feature_dim_ = 0;
};
TORCH_MODULE(CecPolicy);

// TorchScript twin of step() and most_likely_action() in eval mode, without the input checks
// (cec/export adds those and the public methods), the weights at the policy's own paths:
//   _encode_<i>(x) -> [B, F]  the encoder of the i-th image key (sorted)
//   _encode(obs, prev_action) -> [B, hidden]  encode() and the input projection
//   _transformer(x, first, state, inplace)  TransformerXL step (transformer_xl_script)
//   _head(y) -> Dict[str, Tensor]  decode(): the post-block and the head's parameters
//   action_of(params) -> Tensor  most_likely_action()
void cec_policy_script(script::Writer& W, const CecPolicyOptions& options);

}  // namespace cec::models
