// TorchScript source of the BC-RNN evaluation step (bc_rnn.cpp BcRnnEvalPolicy with gmm_eval:
// mode): the LSTM state reset at every episode start and every seq_len steps, one LSTM step,
// the GMM head, the most likely mode's mean.
#include "cec/baselines/robomimic/robomimic_script.h"

#include "cec/core/json.h"
#include "cec/export/options_json.h"

namespace cec::baselines::robomimic {

using namespace exporting::script;

namespace {

std::string bc_rnn_source(const BcRnnNetImpl& net) {
  const auto& o = net.options();
  const std::string Ls = std::to_string(o.rnn_layers), Hs = std::to_string(o.rnn_hidden);
  const std::string K = std::to_string(o.gmm_modes), A = std::to_string(o.action_dim);
  Writer W(net);
  step_input_check_method(W, o.observations);
  obs_encoder_methods(W, "_features", "encoder", o.encoder());

  const std::string hc = "[B, " + Ls + ", " + Hs + "]";
  W.line(0, "def _check_state(self, state: Dict[str, Tensor], B: int):");
  check_state_key(W, 1, "h", hc, kFloat32, "a " + hc + " float32 tensor (the LSTM's h per layer)");
  check_state_key(W, 1, "c", hc, kFloat32, "a " + hc + " float32 tensor (the LSTM's c per layer)");
  check_state_key(W, 1, "counter", "[B]", kInt64, "a [B] int64 tensor (steps into the episode)");
  W.blank();

  W.line(0, "def initial_state(self, batch: int) -> Dict[str, Tensor]:");
  W.line(1, "if batch < 1:");
  W.line(2, fail("initial_state(batch)", "a batch >= 1", "str(batch)"));
  W.line(1, "dev = " + W.w("lstm.weight_ih_l0") + ".device");
  W.line(1, "state: Dict[str, Tensor] = {}");
  W.line(1, "state[\"h\"] = torch.zeros([batch, " + Ls + ", " + Hs + "], dtype=" + code(kFloat32) + ", device=dev)");
  W.line(1, "state[\"c\"] = torch.zeros([batch, " + Ls + ", " + Hs + "], dtype=" + code(kFloat32) + ", device=dev)");
  W.line(1, "state[\"counter\"] = torch.zeros([batch], dtype=" + code(kInt64) + ", device=dev)");
  W.line(1, "return state");
  W.blank();

  W.line(0, std::string("def _step(self, ") + kStepArgs + ") -> Tuple[Dict[str, Tensor], Dict[str, Tensor]]:");
  W.line(1, "B = self._check_inputs(obs, reward, episode_start, first)");
  W.line(1, "self._check_state(state, B)");
  W.line(1, "# robomimic resets the LSTM at every episode start and whenever counter % " + std::to_string(o.seq_len) +
                " == 0 (each training window starts from a zero state).");
  W.line(1, "counter = state[\"counter\"].masked_fill(episode_start.logical_or(first), 0)");
  W.line(1, "reset = (torch.remainder(counter, " + std::to_string(o.seq_len) + ") == 0).view([B, 1, 1])");
  W.line(1, "h0 = state[\"h\"].masked_fill(reset, 0.0)");
  W.line(1, "c0 = state[\"c\"].masked_fill(reset, 0.0)");
  W.line(1, "x = self._features(obs)");
  W.line(1, "hs: List[Tensor] = []");
  W.line(1, "cs: List[Tensor] = []");
  for (int64_t l = 0; l < o.rnn_layers; ++l) {
    const std::string ls = std::to_string(l), sfx = "_l" + ls;
    W.line(1, "# LSTM layer " + ls + " (gates i, f, g, o as torch::nn::LSTM)");
    W.line(1, "gates = torch.linear(x, " + W.w("lstm.weight_ih" + sfx) + ", " + W.w("lstm.bias_ih" + sfx) +
                  ") + torch.linear(h0.select(1, " + ls + "), " + W.w("lstm.weight_hh" + sfx) + ", " +
                  W.w("lstm.bias_hh" + sfx) + ")");
    W.line(1, "g4 = gates.chunk(4, 1)");
    W.line(1, "c = torch.sigmoid(g4[1]) * c0.select(1, " + ls + ") + torch.sigmoid(g4[0]) * torch.tanh(g4[2])");
    W.line(1, "x = torch.sigmoid(g4[3]) * torch.tanh(c)");
    W.line(1, "hs.append(x)");
    W.line(1, "cs.append(c)");
  }
  W.line(1, "# models/gmm_head: tanh means, softplus + min_scale scales, mixture logits.");
  mlp(W, 1, "m", "x", "head.mean_mlp", 1);
  mlp(W, 1, "s", "x", "head.scale_mlp", 1);
  mlp(W, 1, "mix", "x", "head.logit_mlp", 1);
  W.line(1, "means = torch.tanh(m).reshape([B, " + K + ", " + A + "])");
  W.line(1, "scales = (torch.softplus(s, 1, 20) + " + num(o.min_scale) + ").reshape([B, " + K + ", " + A + "])");
  W.line(1, "params: Dict[str, Tensor] = {\"means\": means, \"scales\": scales, \"mix_logits\": mix}");
  W.line(1, "new_state: Dict[str, Tensor] = {\"h\": torch.stack(hs, 1), \"c\": torch.stack(cs, 1), \"counter\": counter + 1}");
  W.line(1, "return params, new_state");
  W.blank();

  W.line(0, std::string("def distribution(self, ") + kStepArgs + ") -> Tuple[Dict[str, Tensor], Dict[str, Tensor]]:");
  W.line(1, "return self._step(obs, reward, episode_start, first, state)");
  W.blank();
  W.line(0, "def action_of(self, params: Dict[str, Tensor]) -> Tensor:");
  W.line(1, "# The mean of the most likely mode (docs/export.md; the native gmm_eval: mode).");
  W.line(1, "means = params[\"means\"]");
  W.line(1, "mode = params[\"mix_logits\"].argmax(-1)");
  W.line(1, "pick = mode.reshape([means.size(0), 1, 1]).expand([means.size(0), 1, " + A + "])");
  W.line(1, "return means.gather(1, pick).squeeze(1)");
  W.blank();
  W.line(0, std::string("def forward(self, ") + kStepArgs + ") -> Tuple[Tensor, Dict[str, Tensor]]:");
  W.line(1, "params, new_state = self._step(obs, reward, episode_start, first, state)");
  W.line(1, "return self.action_of(params), new_state");
  W.blank();
  return W.str();
}

}  // namespace

BaselineScript bc_rnn_script(const BcRnn& bc_rnn) {
  const auto net = bc_rnn.net();
  const auto& o = bc_rnn.options();
  BaselineScript s;
  s.method = "bc_rnn";
  s.source = bc_rnn_source(*net);
  s.weights = {{"", net.get()}};
  s.observations = o.observations;
  s.action = models::ActionSpec{false, 0, o.action_dim};
  s.default_preset = "manip";
  s.options_json = exporting::fields_json(o);
  core::JsonLine e;
  e.add("action", "most likely mode's mean (gmm_eval: mode)").add("reset_every", o.seq_len);
  e.add("native_default", "low-noise sample (mode drawn from the mixture, scale eval_scale)");
  s.evaluation_json = e.str();
  return s;
}

}  // namespace cec::baselines::robomimic
