// DT / AT token model: option checks, per-kind embeddings, step interleaving and the state-token
// action read-out.
#include "cec/baselines/rc/rc_model.h"

#include "cec/core/error.h"

namespace cec::baselines::rc {

namespace {
const char* kRcModelWhere = "RcModel";

std::string sizes_or_undefined(const torch::Tensor& t) {
  return t.defined() ? c10::str(t.sizes()) + " " + c10::toString(t.scalar_type()) : "undefined";
}

void check_bt(const torch::Tensor& t, const char* key, int64_t B, int64_t T, torch::ScalarType type,
              const char* type_name) {
  if (!t.defined() || t.sizes() != torch::IntArrayRef({B, T}) || t.scalar_type() != type)
    fail_input(kRcModelWhere, key, "[" + std::to_string(B) + ", " + std::to_string(T) + "] " + type_name,
               sizes_or_undefined(t));
}
}  // namespace

RcModelOptions RcModelOptions::at() {
  RcModelOptions o;
  o.max_ep_len = 2400;
  o.n_positions = 12000;
  o.tokens = RcTokens::kAt;
  return o;
}

GptOptions RcModelOptions::gpt() const {
  GptOptions g;
  g.width = width;
  g.layers = layers;
  g.heads = heads;
  g.dropout = dropout;
  g.n_positions = n_positions;
  return g;
}

void validate(const RcModelOptions& o, const std::string& where, const std::string& prefix) {
  auto key = [&](const std::string& k) { return prefix + k; };
  if (o.observations.size() != 1)
    fail_input(where, key("observations"), "exactly one key (the state: an image or a symbolic view)",
               std::to_string(o.observations.size()) + " keys");
  const auto& s = o.observations.front();
  const std::string obs_key = key("observations['" + s.key + "']");
  if (s.key.empty()) fail_input(where, key("observations"), "a non-empty key name", "an empty key");
  if (!s.is_image()) fail_input(where, obs_key + ".shape", "[C, H, W]", c10::str(torch::IntArrayRef(s.shape)));
  for (auto d : s.shape)
    if (d < 1) fail_input(where, obs_key + ".shape", "positive sizes", c10::str(torch::IntArrayRef(s.shape)));
  if (s.dtype != core::DType::kUInt8) fail_input(where, obs_key + ".dtype", "uint8", core::dtype_name(s.dtype));
  if (o.encoder == models::EncoderKind::kManip)
    fail_input(where, key("encoder"), "one of: impala, symbolic", core::enum_name(o.encoder));
  if (o.encoder == models::EncoderKind::kSymbolic) (void)models::symbolic_plane_norm(o.symbolic.view(), s.shape[0]);
  if (o.n_actions < 1) fail_input(where, key("n_actions"), "an integer >= 1", std::to_string(o.n_actions));
  if (o.width < 1) fail_input(where, key("width"), "an integer >= 1", std::to_string(o.width));
  if (o.layers < 1) fail_input(where, key("layers"), "an integer >= 1", std::to_string(o.layers));
  if (o.heads < 1 || o.width % o.heads != 0)
    fail_input(where, key("heads"), "a divisor of width (" + std::to_string(o.width) + ")", std::to_string(o.heads));
  if (!(o.dropout >= 0 && o.dropout < 1)) fail_input(where, key("dropout"), "a number in [0, 1)", std::to_string(o.dropout));
  if (o.max_ep_len < 1) fail_input(where, key("max_ep_len"), "an integer >= 1", std::to_string(o.max_ep_len));
  if (o.n_positions < o.tokens_per_step())
    fail_input(where, key("n_positions"), "an integer >= " + std::to_string(o.tokens_per_step()) + " (one step)",
               std::to_string(o.n_positions));
}

RcModelImpl::RcModelImpl(const RcModelOptions& options) : options_(options) {
  validate(options_, kRcModelWhere, "");
  const int64_t w = options_.width;
  const auto& shape = options_.observations.front().shape;
  if (options_.encoder == models::EncoderKind::kImpala) {
    auto o = options_.impala;
    o.in_shape(shape).out_dim(w);
    impala_ = register_module("encoder", models::ImpalaCnn(o));
  } else {
    auto o = options_.symbolic;
    o.in_shape(shape).out_dim(w);
    symbolic_ = register_module("encoder", models::SymbolicEncoder(o));
  }
  embed_timestep_ = register_module("embed_timestep", torch::nn::Embedding(options_.max_ep_len, w));
  embed_return_ = register_module("embed_return", torch::nn::Linear(1, w));
  embed_action_ = register_module("embed_action", torch::nn::Embedding(options_.n_actions, w));
  if (options_.tokens == RcTokens::kAt) {
    embed_reward_ = register_module("embed_reward", torch::nn::Linear(1, w));
    embed_done_ = register_module("embed_done", torch::nn::Embedding(2, w));
  }
  embed_ln_ = register_module("embed_ln", torch::nn::LayerNorm(torch::nn::LayerNormOptions({w}).eps(1e-5)));
  gpt_ = register_module("gpt", Gpt(options_.gpt()));
  predict_action_ = register_module("predict_action", torch::nn::Linear(w, options_.n_actions));

  // HF post_init over the whole model; the GPT's own init already is HF's GPT-2 init (and HF's
  // outer init does not touch GPT-2's Conv1D layers, so the scaled projections survive there).
  torch::NoGradGuard no_grad;
  for (const auto& item : named_modules("", /*include_self=*/false)) {
    if (item.key().rfind("gpt", 0) == 0) continue;
    auto& m = *item.value();
    if (auto* lin = m.as<torch::nn::Linear>()) {
      lin->weight.normal_(0.0, 0.02);
      if (lin->bias.defined()) lin->bias.zero_();
    } else if (auto* emb = m.as<torch::nn::Embedding>()) {
      emb->weight.normal_(0.0, 0.02);
    } else if (auto* ln = m.as<torch::nn::LayerNorm>()) {
      ln->weight.fill_(1.0);
      ln->bias.zero_();
    }
  }
}

torch::Tensor RcModelImpl::state_features(const ObsMap& obs_bt) {
  const auto& x = obs_bt.at(state_key());
  return impala_ ? impala_->forward(x) : symbolic_->forward(x);
}

torch::Tensor RcModelImpl::embed_returns(const torch::Tensor& returns_bn, const torch::Tensor& t_bn) {
  return embed_return_->forward(returns_bn.unsqueeze(-1)) + embed_timestep_->forward(t_bn);
}

torch::Tensor RcModelImpl::embed_states(const torch::Tensor& features_bnw, const torch::Tensor& t_bn) {
  return features_bnw + embed_timestep_->forward(t_bn);
}

torch::Tensor RcModelImpl::embed_actions(const torch::Tensor& actions_bn, const torch::Tensor& t_bn) {
  return embed_action_->forward(actions_bn) + embed_timestep_->forward(t_bn);
}

torch::Tensor RcModelImpl::embed_rewards(const torch::Tensor& rewards_bn, const torch::Tensor& t_bn) {
  check(static_cast<bool>(embed_reward_), "RcModel::embed_rewards: the model has no reward tokens (tokens: dt)");
  return embed_reward_->forward(rewards_bn.unsqueeze(-1)) + embed_timestep_->forward(t_bn);
}

torch::Tensor RcModelImpl::embed_dones(const torch::Tensor& dones_bn, const torch::Tensor& t_bn) {
  check(static_cast<bool>(embed_done_), "RcModel::embed_dones: the model has no completion tokens (tokens: dt)");
  return embed_done_->forward(dones_bn) + embed_timestep_->forward(t_bn);
}

std::pair<torch::Tensor, torch::Tensor> RcModelImpl::step_tokens(const RcSteps& steps, torch::Tensor features_btw) {
  const int64_t B = steps.batch(), T = steps.steps(), K = options_.tokens_per_step(), w = options_.width;
  if (!features_btw.defined()) features_btw = state_features(steps.obs);
  const auto& t = steps.timesteps;
  std::vector<torch::Tensor> kinds{embed_returns(steps.returns, t), embed_states(features_btw, t),
                                   embed_actions(steps.actions, t)};
  if (K == 5) {
    kinds.push_back(embed_rewards(steps.rewards, t));
    kinds.push_back(embed_dones(steps.dones, t));
  }
  auto tokens_blw = torch::stack(kinds, 2).reshape({B, K * T, w});
  auto mask_bl = steps.mask.unsqueeze(2).expand({B, T, K}).reshape({B, K * T});
  return {tokens_blw, mask_bl};
}

GptOutput RcModelImpl::transform(const torch::Tensor& tokens_blw, const torch::Tensor& key_mask_bl,
                                 const GptCache& past, at::Generator* gen) {
  return gpt_->forward(embed_ln_->forward(tokens_blw), key_mask_bl, past, gen);
}

torch::Tensor RcModelImpl::action_logits(const torch::Tensor& hidden_bnw) { return predict_action_->forward(hidden_bnw); }

void RcModelImpl::check_steps(const RcSteps& steps) const {
  if (!steps.actions.defined() || steps.actions.dim() != 2)
    fail_input(kRcModelWhere, "actions", "[B, T] int64", sizes_or_undefined(steps.actions));
  const int64_t B = steps.batch(), T = steps.steps(), K = options_.tokens_per_step();
  check_bt(steps.actions, "actions", B, T, torch::kLong, "int64");
  check_bt(steps.mask, "mask", B, T, torch::kBool, "bool");
  check_bt(steps.returns, "returns", B, T, torch::kFloat, "float32");
  check_bt(steps.timesteps, "timesteps", B, T, torch::kLong, "int64");
  if (K == 5) {
    check_bt(steps.rewards, "rewards", B, T, torch::kFloat, "float32");
    check_bt(steps.dones, "dones", B, T, torch::kLong, "int64");
    if (steps.dones.numel() > 0 && (steps.dones.min().item<int64_t>() < 0 || steps.dones.max().item<int64_t>() > 1))
      fail_input(kRcModelWhere, "dones", "0 or 1", "values in [" + std::to_string(steps.dones.min().item<int64_t>()) + ", " +
                                              std::to_string(steps.dones.max().item<int64_t>()) + "]");
  }
  if (K * T > options_.n_positions)
    fail_input(kRcModelWhere, "n_positions", "at least the sequence's " + std::to_string(K * T) + " tokens (" +
                                          std::to_string(T) + " steps x " + std::to_string(K) + ")",
               std::to_string(options_.n_positions));
  if (steps.timesteps.numel() > 0) {
    const int64_t lo = steps.timesteps.min().item<int64_t>(), hi = steps.timesteps.max().item<int64_t>();
    if (lo < 0 || hi >= options_.max_ep_len)
      fail_input(kRcModelWhere, "max_ep_len", "more than the largest timestep (" + std::to_string(hi) + ")",
                 std::to_string(options_.max_ep_len) + (lo < 0 ? " (and a negative timestep)" : ""));
  }
  if (steps.actions.numel() > 0) {
    const int64_t lo = steps.actions.min().item<int64_t>(), hi = steps.actions.max().item<int64_t>();
    if (lo < 0 || hi >= options_.n_actions)
      fail_input(kRcModelWhere, "actions", "values in [0, " + std::to_string(options_.n_actions) + ")",
                 "values in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  const auto& spec = options_.observations.front();
  const auto it = steps.obs.find(spec.key);
  std::vector<int64_t> want{B, T};
  want.insert(want.end(), spec.shape.begin(), spec.shape.end());
  const std::string okey = "obs['" + spec.key + "']";
  if (it == steps.obs.end()) fail_input(kRcModelWhere, okey, c10::str(torch::IntArrayRef(want)) + " uint8", "no such key");
  if (!it->second.defined() || it->second.sizes() != torch::IntArrayRef(want) || it->second.scalar_type() != torch::kByte)
    fail_input(kRcModelWhere, okey, c10::str(torch::IntArrayRef(want)) + " uint8", sizes_or_undefined(it->second));
}

torch::Tensor RcModelImpl::forward(const RcSteps& steps, at::Generator* gen) {
  check_steps(steps);
  const int64_t B = steps.batch(), T = steps.steps(), K = options_.tokens_per_step(), w = options_.width;
  const auto [tokens_blw, mask_bl] = step_tokens(steps);
  const auto hidden_blw = transform(tokens_blw, mask_bl, {}, gen).hidden_blw;
  // Token 1 of each step's K tokens is its state token.
  return action_logits(hidden_blw.view({B, T, K, w}).select(2, 1));
}

torch::Tensor masked_action_loss(const torch::Tensor& logits_bta, const torch::Tensor& actions_bt,
                                 const torch::Tensor& mask_bt) {
  const auto ce_bt = torch::nll_loss(torch::log_softmax(logits_bta, -1).flatten(0, 1), actions_bt.flatten(),
                                     /*weight=*/{}, at::Reduction::None)
                         .view(actions_bt.sizes());
  const auto m = mask_bt.to(ce_bt.scalar_type());
  return (ce_bt * m).sum() / m.sum().clamp_min(1.0);
}

double masked_accuracy(const torch::Tensor& logits_bta, const torch::Tensor& actions_bt, const torch::Tensor& mask_bt) {
  torch::NoGradGuard no_grad;
  const auto hit = (logits_bta.argmax(-1) == actions_bt) & mask_bt;
  const double n = mask_bt.sum().item<double>();
  return n > 0 ? hit.sum().item<double>() / n : 0.0;
}

}  // namespace cec::baselines::rc
