// TorchScript source of the DT / AT evaluation step (dt.cpp DtEvalPolicy, at.cpp AtEvalPolicy
// "release"), batched: every row is one run, its tokens in a shared [B, P] layout where a row's
// absent tokens are masked (a masked key gets no weight, so a row's action depends on its own
// tokens only, as the native per-run caches).
#include "cec/baselines/rc/rc_script.h"

#include <cmath>

#include "cec/baselines/rc/gpt_script.h"
#include "cec/core/error.h"
#include "cec/export/options_json.h"

namespace cec::baselines::rc {

using namespace exporting::script;

namespace {

std::string i(int64_t v) { return std::to_string(v); }

// The per-row state keys after the token cache: name, dtype code, spec text.
struct RowKey {
  const char* name;
  int dtype;
  const char* spec;
};

std::vector<RowKey> row_keys(bool at) {
  std::vector<RowKey> keys{{"t", kInt64, "a [B] int64 tensor (steps into the current episode)"},
                           {"prev_action", kInt64, "a [B] int64 tensor (-1 = none)"},
                           {"episode_reward", kFloat64, "a [B] float64 tensor"},
                           {"episodes_done", kInt64, "a [B] int64 tensor"}};
  if (at) {
    keys.push_back({"prev_reward", kFloat64, "a [B] float64 tensor"});
    keys.push_back({"prev_done", kInt64, "a [B] int64 tensor in {0, 1}"});
  }
  return keys;
}

}  // namespace

std::string rc_policy_source(const RcModelImpl& model, const RcScriptOptions& so) {
  const auto& o = model.options();
  const bool at = o.tokens == RcTokens::kAt;
  check(!at || so.mode == ReturnMode::kRelease, "rc_policy_source: AT exports only mode release");
  const int64_t K = o.tokens_per_step(), w = o.width, nh = o.heads, hd = w / nh, L = o.layers;
  const auto& skey = o.observations.front();
  Writer W(model);

  step_input_check_method(W, o.observations);

  // State checks.
  W.line(0, "def _check_state(self, state: Dict[str, Tensor], B: int):");
  W.line(1, "# The token cache of P tokens (P grows and shrinks) and the per-run bookkeeping.");
  W.line(1, "if \"mask\" not in state:");
  W.line(2, fail("state['mask']", "a [B, P] bool tensor", "\"no such key (initial_state(B) makes a state)\""));
  W.line(1, "m = state[\"mask\"]");
  W.line(1, "if m.dim() != 2 or m.size(0) != B or m.dtype != " + code(kBool) + ":");
  W.line(2, fail("state['mask']", "a [B, P] bool tensor", "\"shape \" + str(m.shape) + \" dtype \" + self._dtype_name(m)", true));
  W.line(1, "P = m.size(1)");
  check_state_key(W, 1, "episode", "[B, P]", kInt64, "a [B, P] int64 tensor (P = state['mask'].size(1))");
  const std::string kv = "[B, " + i(nh) + ", P, " + i(hd) + "]";
  for (int64_t l = 0; l < L; ++l)
    for (const char* p : {"k_", "v_"})
      check_state_key(W, 1, p + i(l), kv, kFloat32, "a " + kv + " float32 tensor (P = state['mask'].size(1))");
  for (const auto& k : row_keys(at)) check_state_key(W, 1, k.name, "[B]", k.dtype, k.spec);
  W.blank();

  // The state encoder (RcModel::state_features).
  ImageEncoderSpec enc;
  enc.kind = o.encoder;
  enc.impala = o.impala;
  enc.symbolic = o.symbolic;
  image_encoder_method(W, "_encode_state", "encoder", skey, enc);

  gpt_method(W, "_gpt", "gpt", o.gpt());

  // initial_state
  W.line(0, "def initial_state(self, batch: int) -> Dict[str, Tensor]:");
  W.line(1, "if batch < 1:");
  W.line(2, fail("initial_state(batch)", "a batch >= 1", "str(batch)"));
  W.line(1, "dev = " + W.w("predict_action.weight") + ".device");
  W.line(1, "state: Dict[str, Tensor] = {}");
  W.line(1, "state[\"mask\"] = torch.zeros([batch, 0], dtype=" + code(kBool) + ", device=dev)");
  W.line(1, "state[\"episode\"] = torch.zeros([batch, 0], dtype=" + code(kInt64) + ", device=dev)");
  for (int64_t l = 0; l < L; ++l)
    for (const char* p : {"k_", "v_"})
      W.line(1, "state[\"" + std::string(p) + i(l) + "\"] = torch.zeros([batch, " + i(nh) + ", 0, " + i(hd) +
                    "], dtype=" + code(kFloat32) + ", device=dev)");
  for (const auto& k : row_keys(at)) {
    const std::string fill = std::string(k.name) == "prev_action" ? "-1" : "0";
    W.line(1, "state[\"" + std::string(k.name) + "\"] = torch.full([batch], " + fill + ", dtype=" + code(k.dtype) +
                  ", device=dev)");
  }
  W.line(1, "return state");
  W.blank();

  // One step.
  const std::string target = num(so.target_return);
  const std::string N = i(so.context_episodes), last_t = i(o.max_ep_len - 1);
  auto temb = [&](const std::string& t) { return "torch.embedding(" + W.w("embed_timestep.weight") + ", " + t + ")"; };
  W.line(0, std::string("def _step(self, ") + kStepArgs + ") -> Tuple[Tensor, Tensor, Dict[str, Tensor]]:");
  W.line(1, "B = self._check_inputs(obs, reward, episode_start, first)");
  W.line(1, "self._check_state(state, B)");
  W.line(1, "start = episode_start.logical_or(first)");
  W.line(1, "cont = start.logical_not()");
  W.line(1, "mask = state[\"mask\"]");
  W.line(1, "ep = state[\"episode\"]");
  W.line(1, "done = state[\"episodes_done\"]");
  W.line(1, "t = state[\"t\"]");
  W.line(1, "# first: the run starts, every token is forgotten.");
  W.line(1, "mask = mask.logical_and(first.logical_not().unsqueeze(1))");
  W.line(1, "ep = ep.masked_fill(first.unsqueeze(1), -1)");
  W.line(1, "done = done.masked_fill(first, 0)");
  W.line(1, "# The reward of the previous action (rows continuing an episode; observe() natively).");
  W.line(1, "r = torch.where(cont, reward.to(" + code(kFloat64) + "), torch.zeros_like(state[\"episode_reward\"]))");
  W.line(1, "episode_reward = torch.where(cont, state[\"episode_reward\"] + r, torch.zeros_like(r))");
  if (at) {
    W.line(1, "prev_reward = r");
    W.line(1, "# The release's d = 1[reward so far >= target] after every step.");
    W.line(1, "prev_done = torch.where(cont, (episode_reward >= " + target + ").to(" + code(kInt64) +
                  "), torch.zeros_like(state[\"prev_done\"]))");
  }
  W.line(1, "# An episode start (not first) finishes the previous episode (if it had a step): its tokens");
  W.line(1, "# join the context; the context is the last " + N + " finished episodes, their tokens as computed");
  W.line(1, "# (also those dropped over n_positions meanwhile); older episodes' tokens are dropped.");
  W.line(1, "done = done + (episode_start.logical_and(first.logical_not()).logical_and(t > 0)).to(" + code(kInt64) + ")");
  W.line(1, "lo = (done - " + N + ").unsqueeze(1)");
  W.line(1, "starting = start.unsqueeze(1)");
  W.line(1, "ep = ep.masked_fill(starting.logical_and(ep < lo), -1)");
  W.line(1, "mask = torch.where(starting, (ep >= lo).logical_and(ep < done.unsqueeze(1)), mask)");
  W.line(1, "t = t.masked_fill(start, 0)");
  W.line(1, "prev = state[\"prev_action\"].masked_fill(start, -1)");
  W.line(1, "# Tokens of this step: the previous step's (a" + std::string(at ? ", r, d" : "") +
                ") at t - 1 (absent at an episode's first step), then (R, s) at t.");
  W.line(1, "ts = t.clamp(0, " + last_t + ")");
  W.line(1, "ts_prev = (t - 1).clamp(0, " + last_t + ")");
  if (so.mode == ReturnMode::kRelease) W.line(1, "ret = torch.full([B], " + target + ", dtype=" + code(kFloat64) + ", device=t.device)");
  else W.line(1, "ret = " + target + " - episode_reward");
  W.line(1, "has_prev = prev >= 0");
  W.line(1, "a_tok = torch.embedding(" + W.w("embed_action.weight") + ", prev.clamp(0)) + " + temb("ts_prev"));
  if (at) {
    W.line(1, "r_tok = " + linear(W, "prev_reward.to(" + code(kFloat32) + ").unsqueeze(1)", "embed_reward") + " + " +
                  temb("ts_prev"));
    W.line(1, "d_tok = torch.embedding(" + W.w("embed_done.weight") + ", prev_done) + " + temb("ts_prev"));
  }
  W.line(1, "R_tok = " + linear(W, "ret.to(" + code(kFloat32) + ").unsqueeze(1)", "embed_return") + " + " + temb("ts"));
  W.line(1, "s_tok = self._encode_state(obs[" + py_str(skey.key) + "]) + " + temb("ts"));
  W.line(1, "real = torch.ones_like(has_prev)");
  if (at) {
    W.line(1, "tokens = torch.stack([a_tok, r_tok, d_tok, R_tok, s_tok], 1)");
    W.line(1, "new_mask = torch.stack([has_prev, has_prev, has_prev, real, real], 1)");
  } else {
    W.line(1, "tokens = torch.stack([a_tok, R_tok, s_tok], 1)");
    W.line(1, "new_mask = torch.stack([has_prev, real, real], 1)");
  }
  W.line(1, "# Over n_positions (" + i(o.n_positions) + ") tokens the oldest attended ones are dropped (feed_tokens);");
  W.line(1, "# the current episode's are lost, the context's come back at the next episode start.");
  W.line(1, "over = (mask.sum(1) + new_mask.sum(1) - " + i(o.n_positions) + ").clamp(0)");
  W.line(1, "dropped = mask.logical_and(torch.cumsum(mask.to(" + code(kInt64) + "), 1) <= over.unsqueeze(1))");
  W.line(1, "mask = mask.logical_and(dropped.logical_not())");
  W.line(1, "ep = ep.masked_fill(dropped.logical_and(ep == done.unsqueeze(1)), -1)");
  W.line(1, "# Columns no row will attend again are cut from the front.");
  W.line(1, "keep_from = 0");
  W.line(1, "if ep.size(1) > 0:");
  W.line(2, "alive = (ep >= 0).any(0)");
  W.line(2, "keep_from = int(alive.to(" + code(kInt64) + ").argmax()) if bool(alive.any()) else ep.size(1)");
  W.line(1, "past_k: List[Tensor] = []");
  W.line(1, "past_v: List[Tensor] = []");
  for (int64_t l = 0; l < L; ++l) {
    W.line(1, "past_k.append(state[\"k_" + i(l) + "\"].narrow(2, keep_from, ep.size(1) - keep_from))");
    W.line(1, "past_v.append(state[\"v_" + i(l) + "\"].narrow(2, keep_from, ep.size(1) - keep_from))");
  }
  W.line(1, "mask = mask.narrow(1, keep_from, ep.size(1) - keep_from)");
  W.line(1, "ep = ep.narrow(1, keep_from, ep.size(1) - keep_from)");
  W.line(1, "key_mask = torch.cat([mask, new_mask], 1)");
  W.line(1, "x = " + layer_norm(W, "tokens", "embed_ln", w));
  W.line(1, "hidden, keys, values = self._gpt(x, key_mask, past_k, past_v)");
  W.line(1, "logits = " + linear(W, "hidden.select(1, " + i(K - 1) + ")", "predict_action"));
  W.line(1, "action = logits.argmax(-1)");
  W.line(1, "new_state: Dict[str, Tensor] = {}");
  W.line(1, "new_state[\"mask\"] = key_mask");
  W.line(1, "new_state[\"episode\"] = torch.cat([ep, torch.where(new_mask, done.unsqueeze(1), torch.full_like(new_mask, -1, dtype=" +
                code(kInt64) + "))], 1)");
  for (int64_t l = 0; l < L; ++l) {
    W.line(1, "new_state[\"k_" + i(l) + "\"] = keys[" + i(l) + "]");
    W.line(1, "new_state[\"v_" + i(l) + "\"] = values[" + i(l) + "]");
  }
  W.line(1, "new_state[\"t\"] = t + 1");
  W.line(1, "new_state[\"prev_action\"] = action");
  W.line(1, "new_state[\"episode_reward\"] = episode_reward");
  W.line(1, "new_state[\"episodes_done\"] = done");
  if (at) {
    W.line(1, "new_state[\"prev_reward\"] = prev_reward");
    W.line(1, "new_state[\"prev_done\"] = prev_done");
  }
  W.line(1, "return action, logits, new_state");
  W.blank();

  W.line(0, std::string("def distribution(self, ") + kStepArgs + ") -> Tuple[Dict[str, Tensor], Dict[str, Tensor]]:");
  W.line(1, "action, logits, new_state = self._step(obs, reward, episode_start, first, state)");
  W.line(1, "params: Dict[str, Tensor] = {\"logits\": logits}");
  W.line(1, "return params, new_state");
  W.blank();
  W.line(0, "def action_of(self, params: Dict[str, Tensor]) -> Tensor:");
  W.line(1, "# The greedy action (argmax of the logits), as the native evaluation.");
  W.line(1, "return params[\"logits\"].argmax(-1)");
  W.blank();
  W.line(0, std::string("def forward(self, ") + kStepArgs + ") -> Tuple[Tensor, Dict[str, Tensor]]:");
  W.line(1, "action, logits, new_state = self._step(obs, reward, episode_start, first, state)");
  W.line(1, "return action, new_state");
  W.blank();
  return W.str();
}

namespace {

BaselineScript rc_script(const RcAlgorithm& algorithm, const std::string& options_json, const RcScriptOptions& so) {
  const auto model = algorithm.model();
  if (std::isnan(so.target_return))
    fail_input(algorithm.method(), "target_return", "a number (configured, or taken from the data / a checkpoint)", "NaN");
  BaselineScript s;
  s.method = algorithm.method();
  s.source = rc_policy_source(*model, so);
  s.weights = {{"", model.get()}};
  s.observations = model->options().observations;
  s.action = models::ActionSpec{true, model->options().n_actions, 0};
  s.default_preset = "maze";
  s.options_json = options_json;
  core::JsonLine e;
  e.add("target_return", so.target_return).add("mode", core::enum_name(so.mode)).add("context_episodes", so.context_episodes);
  e.add("tokens_per_step", model->options().tokens_per_step()).add("n_positions", model->options().n_positions);
  e.add("action", "argmax");
  s.evaluation_json = e.str();
  return s;
}

}  // namespace

BaselineScript dt_script(const Dt& dt) {
  RcScriptOptions so;
  so.target_return = dt.target_return();
  so.mode = dt.options().mode;
  so.context_episodes = 0;
  return rc_script(dt, exporting::fields_json(dt.options()), so);
}

BaselineScript at_script(const At& at) {
  if (at.options().mode != ReturnMode::kRelease)
    fail_input("at", "mode", "release (the exported AT reproduces the release's evaluation; docs/export.md)",
               std::string("\"") + core::enum_name(at.options().mode) + "\"");
  RcScriptOptions so;
  so.target_return = at.target_return();
  so.mode = ReturnMode::kRelease;
  so.context_episodes = at.options().eval_context_episodes;
  return rc_script(at, exporting::fields_json(at.options()), so);
}

}  // namespace cec::baselines::rc
