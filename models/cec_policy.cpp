// CEC policy: option validation, feature composition, the post-block of the release and the
// dispatch to the configured head.
#include "models/cec_policy.h"

#include <algorithm>
#include <set>

#include "cec/core/error.h"
#include "cec/core/torch_dtype.h"
#include "models/fan_in_init.h"
#include "models/layer_norm.h"
#include "models/image_encoder_script.h"
#include "models/script_writer.h"

namespace cec::models {

namespace {
const char* kWhere = "CecPolicyOptions";

std::string shape_str(const std::vector<int64_t>& lead, const std::vector<int64_t>& shape) {
  std::vector<int64_t> all = lead;
  all.insert(all.end(), shape.begin(), shape.end());
  return c10::str(torch::IntArrayRef(all));
}

torch::ScalarType dtype_of(const core::ObsSpec& k) {
  return core::to_torch(k.dtype);
}
}  // namespace

CecPolicyOptions CecPolicyOptions::maze() { return CecPolicyOptions{}; }

CecPolicyOptions CecPolicyOptions::manip() {
  CecPolicyOptions o;
  o.observations({{"agentview_image", {3, 84, 84}, core::DType::kUInt8},
                  {"robot0_eye_in_hand_image", {3, 84, 84}, core::DType::kUInt8},
                  {"robot0_eef_pos", {3}, core::DType::kFloat32},
                  {"robot0_eef_quat", {4}, core::DType::kFloat32},
                  {"robot0_gripper_qpos", {2}, core::DType::kFloat32}});
  o.encoder(EncoderKind::kManip);
  o.use_prev_action(false);
  o.txl().hidden(400).layers(2).heads(8).pointwise_ratio(4).context_len(200).memory_size(400);
  o.head(HeadKind::kGmm);
  return o;
}

ActionSpec CecPolicyOptions::action_spec() const {
  ActionSpec a;
  a.discrete = head_ == HeadKind::kCategorical;
  if (a.discrete) a.n_actions = categorical_.n_actions();
  else a.action_dim = gmm_.action_dim();
  return a;
}

CecPolicyImpl::CecPolicyImpl(CecPolicyOptions options) : options_(std::move(options)) {
  if (options_.observations().empty()) fail_input(kWhere, "observations", "at least one key", "an empty list");

  std::set<std::string> seen;
  std::vector<core::ObsSpec> low_dim, images;
  for (const auto& k : options_.observations()) {
    const std::string key = "observations['" + k.key + "']";
    if (k.key.empty()) fail_input(kWhere, "observations", "non-empty key names", "an empty key");
    if (!seen.insert(k.key).second) fail_input(kWhere, key, "each key once", "a duplicate");
    if (k.dtype != core::DType::kUInt8 && k.dtype != core::DType::kFloat32)
      fail_input(kWhere, key + ".dtype", "uint8 or float32", core::dtype_name(k.dtype));
    if (!k.is_image() && !k.is_low_dim())
      fail_input(kWhere, key + ".shape", "[C, H, W] (image) or [D] (low-dim)", c10::str(torch::IntArrayRef(k.shape)));
    for (auto s : k.shape)
      if (s < 1) fail_input(kWhere, key + ".shape", "positive sizes", c10::str(torch::IntArrayRef(k.shape)));
    (k.is_image() ? images : low_dim).push_back(k);
  }
  std::sort(images.begin(), images.end(), [](const core::ObsSpec& a, const core::ObsSpec& b) { return a.key < b.key; });

  for (const auto& k : images) {
    image_keys_.push_back(k.key);
    const std::string name = "encoder_" + k.key;
    if (options_.encoder() == EncoderKind::kImpala) {
      auto o = options_.impala();
      o.in_shape(k.shape);
      impalas_.push_back(register_module(name, ImpalaCnn(o)));
      feature_dim_ += o.out_dim();
    } else if (options_.encoder() == EncoderKind::kSymbolic) {
      auto o = options_.symbolic();
      o.in_shape(k.shape);
      symbolics_.push_back(register_module(name, SymbolicEncoder(o)));
      feature_dim_ += o.out_dim();
    } else {
      auto o = options_.camera();
      o.in_shape(k.shape);
      cameras_.push_back(register_module(name, ResNetSpatialSoftmax(o)));
      feature_dim_ += cameras_.back()->out_dim();
    }
  }
  if (!low_dim.empty()) {
    low_dim_ = register_module("low_dim", LowDimConcat(low_dim));
    feature_dim_ += low_dim_->out_dim();
  }
  if (options_.use_prev_action()) {
    if (options_.head() != HeadKind::kCategorical)
      fail_input(kWhere, "use_prev_action", "false with the gmm head (the previous action is a discrete embedding)",
                 "true");
    auto o = options_.prev_action();
    o.n_actions(options_.categorical().n_actions());
    prev_action_ = register_module("prev_action", PrevActionEmbedding(o));
    feature_dim_ += o.dim();
  }

  const int64_t d = options_.txl().hidden();
  in_proj_ = register_module("in_proj", torch::nn::Linear(feature_dim_, d));
  fan_in_init(in_proj_, 1.0);  // our choice (the release is silent): docs/transformer_xl.md
  txl_ = register_module("transformer", TransformerXL(options_.txl()));
  post_ln0_ = register_module("post_ln0", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  // The release's last layer is a fan-in-initialised layer with its LayerNorm first, hence no bias.
  post_linear_ = register_module("post_linear", torch::nn::Linear(torch::nn::LinearOptions(d, d).bias(false)));
  fan_in_init(post_linear_, 1.0);
  post_ln1_ = register_module("post_ln1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  if (options_.head() == HeadKind::kCategorical) categorical_ = register_module("head", CategoricalHead(d, options_.categorical()));
  else gmm_ = register_module("head", GmmHead(d, options_.gmm()));
}

PolicyState CecPolicyImpl::initial_state(int64_t batch, torch::Device device) const {
  return {txl_->initial_state(batch, device)};
}

void CecPolicyImpl::check_inputs(const ObsMap& obs, const torch::Tensor& prev, const torch::Tensor& first,
                                 int64_t lead_dims) const {
  const char* where = lead_dims == 2 ? "CecPolicy::forward" : "CecPolicy::act";
  const std::string lead_name = lead_dims == 2 ? "[B, T" : "[B";
  if (!first.defined() || first.dim() != lead_dims || first.scalar_type() != torch::kBool)
    fail_input(where, "first", lead_name + "] bool",
               first.defined() ? c10::str(first.sizes()) + " " + c10::toString(first.scalar_type()) : "undefined");
  const auto lead = first.sizes().vec();
  for (const auto& k : options_.observations()) {
    const auto it = obs.find(k.key);
    const std::string key = "obs['" + k.key + "']";
    if (it == obs.end()) fail_input(where, key, "a " + shape_str(lead, k.shape) + " " + core::dtype_name(k.dtype) + " tensor", "no such key");
    const auto& x = it->second;
    std::vector<int64_t> want = lead;
    want.insert(want.end(), k.shape.begin(), k.shape.end());
    if (!x.defined() || x.sizes() != torch::IntArrayRef(want))
      fail_input(where, key, "shape " + shape_str(lead, k.shape), x.defined() ? c10::str(x.sizes()) : "undefined");
    if (x.scalar_type() != dtype_of(k))
      fail_input(where, key, "dtype " + std::string(core::dtype_name(k.dtype)), std::string(c10::toString(x.scalar_type())));
  }
  if (options_.use_prev_action()) {
    if (!prev.defined() || prev.sizes() != first.sizes() || prev.scalar_type() != torch::kLong)
      fail_input(where, "prev_actions", lead_name + "] int64 like first " + c10::str(first.sizes()),
                 prev.defined() ? c10::str(prev.sizes()) + " " + c10::toString(prev.scalar_type()) : "undefined");
  }
}

torch::Tensor CecPolicyImpl::encode(const ObsMap& obs_bt, const torch::Tensor& prev_actions_bt, core::Rng* rng) {
  std::vector<torch::Tensor> feats;
  for (size_t i = 0; i < image_keys_.size(); ++i) {
    const auto& x = obs_bt.at(image_keys_[i]);
    if (!impalas_.empty()) feats.push_back(impalas_[i]->forward(x));
    else if (!symbolics_.empty()) feats.push_back(symbolics_[i]->forward(x));
    else feats.push_back(cameras_[i]->forward(x, rng));
  }
  if (low_dim_) feats.push_back(low_dim_->forward(obs_bt));
  if (prev_action_) feats.push_back(prev_action_->forward(prev_actions_bt));
  return in_proj_->forward(torch::cat(feats, -1));
}

HeadParams CecPolicyImpl::decode(const torch::Tensor& y) {
  auto h = deterministic_layer_norm(post_ln0_, torch::relu(y));
  h = deterministic_layer_norm(post_ln1_, torch::relu(post_linear_->forward(h)));
  return categorical_ ? categorical_->forward(h) : gmm_->forward(h);
}

PolicyOutput CecPolicyImpl::forward(const ObsMap& obs_bt, const torch::Tensor& prev_actions_bt,
                                    const torch::Tensor& first_bt, const PolicyState& state, core::Rng* rng) {
  check_inputs(obs_bt, prev_actions_bt, first_bt, 2);
  const auto x_btd = encode(obs_bt, prev_actions_bt, rng);
  auto [y_btd, txl_state] = txl_->forward(x_btd, first_bt, state.txl);
  return {decode(y_btd), PolicyState{std::move(txl_state)}};
}

torch::Tensor CecPolicyImpl::log_prob(const HeadParams& params, const torch::Tensor& actions) const {
  return categorical_ ? categorical_->log_prob(params, actions) : gmm_->log_prob(params, actions);
}

torch::Tensor CecPolicyImpl::nll_sum(const HeadParams& params, const torch::Tensor& actions,
                                     const torch::Tensor& mask_bt) const {
  const auto lp = log_prob(params, actions);
  if (mask_bt.sizes() != lp.sizes())
    fail_input("CecPolicy::nll_sum", "mask", "shape " + c10::str(lp.sizes()), c10::str(mask_bt.sizes()));
  // A padded step may hold any action value; where(), not a product, keeps its (possibly -inf)
  // log-prob out of the sum and out of the gradient.
  return -torch::where(mask_bt.to(torch::kBool), lp, torch::zeros_like(lp)).sum();
}

HeadParams CecPolicyImpl::step(const ObsMap& obs_b, const torch::Tensor& prev_action_b, const torch::Tensor& first_b,
                               PolicyState& state, core::Rng* rng) {
  torch::NoGradGuard no_grad;
  check_inputs(obs_b, prev_action_b, first_b, 1);
  ObsMap obs_bt;
  for (const auto& k : options_.observations()) obs_bt[k.key] = obs_b.at(k.key).unsqueeze(1);
  const auto prev_bt = options_.use_prev_action() ? prev_action_b.unsqueeze(1) : torch::Tensor();
  const auto x_bd = encode(obs_bt, prev_bt, rng).squeeze(1);
  return decode(txl_->step(x_bd, first_b, state.txl));
}

torch::Tensor CecPolicyImpl::act(const ObsMap& obs_b, const torch::Tensor& prev_action_b, const torch::Tensor& first_b,
                                 PolicyState& state, bool deterministic, core::Rng* rng) {
  torch::NoGradGuard no_grad;
  // Checked before the step so that a refused call leaves the memory untouched.
  check(rng != nullptr || (categorical_ && deterministic),
        "CecPolicy::act: sampling (and the GMM's low-noise evaluation) needs a generator; rng is null");
  return sample(step(obs_b, prev_action_b, first_b, state, rng), deterministic, rng);
}

torch::Tensor CecPolicyImpl::most_likely_action(const HeadParams& params) const {
  if (categorical_) return params.logits_na.argmax(-1);
  return gmm_->mode_mean(params);
}

torch::Tensor CecPolicyImpl::sample(const HeadParams& params, bool deterministic, core::Rng* rng) const {
  check(rng != nullptr || (categorical_ && deterministic),
        "CecPolicy::sample: sampling (and the GMM's low-noise evaluation) needs a generator; rng is null");
  if (categorical_) return categorical_->act(params, deterministic, rng);
  return gmm_->act(params, deterministic, *rng);
}

void cec_policy_script(script::Writer& W, const CecPolicyOptions& o) {
  using script::layer_norm;
  using script::linear;
  std::vector<core::ObsSpec> images, low_dim;
  for (const auto& k : o.observations()) (k.is_image() ? images : low_dim).push_back(k);
  std::sort(images.begin(), images.end(), [](const core::ObsSpec& a, const core::ObsSpec& b) { return a.key < b.key; });
  ImageEncoderSpec e;
  e.kind = o.encoder();
  e.impala = o.impala();
  e.symbolic = o.symbolic();
  e.camera = o.camera();
  for (size_t i = 0; i < images.size(); ++i)
    image_encoder_script(W, "_encode_" + std::to_string(i), "encoder_" + images[i].key, images[i], e);

  W.line(0, "def _encode(self, obs: Dict[str, Tensor], prev_action: Optional[Tensor]) -> Tensor:");
  W.line(1, "# models/cec_policy encode(): image features (sorted keys), low-dim (sorted keys), previous action.");
  W.line(1, "feats: List[Tensor] = []");
  for (size_t i = 0; i < images.size(); ++i)
    W.line(1, "feats.append(self._encode_" + std::to_string(i) + "(obs[" + script::py_str(images[i].key) + "]))");
  low_dim_script(W, 1, low_dim, "obs", "feats");
  if (o.use_prev_action()) {
    auto pa = o.prev_action();
    pa.n_actions(o.categorical().n_actions());
    W.line(1, "if prev_action is not None:");
    const std::string embedding = prev_action_script(W, pa, 2, "prev_action", "prev_action");
    W.line(2, "feats.append(" + embedding + ")");
  }
  W.line(1, "return " + linear(W, "torch.cat(feats, -1)", "in_proj"));
  W.blank();

  transformer_xl_script(W, o.txl(), "_transformer", "transformer");

  const int64_t D = o.txl().hidden();
  const bool categorical = o.head() == HeadKind::kCategorical;
  W.line(0, "def _head(self, y: Tensor) -> Dict[str, Tensor]:");
  W.line(1, "# Post-block of the release (ReLU, LN, Linear, ReLU, LN), then the action head.");
  W.line(1, "h = " + layer_norm(W, "torch.relu(y)", "post_ln0", D));
  W.line(1, "h = " + layer_norm(W, "torch.relu(" + linear(W, "h", "post_linear") + ")", "post_ln1", D));
  if (categorical) categorical_head_script(W, o.categorical(), 1, "h", "head");
  else gmm_head_script(W, o.gmm(), 1, "h", "head");
  W.line(1, "return params");
  W.blank();

  W.line(0, "def action_of(self, params: Dict[str, Tensor]) -> Tensor:");
  if (categorical) categorical_action_script(W, 1);
  else gmm_mode_mean_script(W, o.gmm(), 1);
  W.blank();
}

}  // namespace cec::models
