// TorchScript source of the CQL evaluation step (cql.cpp CqlEvalPolicy, greedy): tanh of the
// actor's mean; stateless.
#include "cec/baselines/robomimic/robomimic_script.h"

#include "cec/core/json.h"
#include "cec/export/options_json.h"

namespace cec::baselines::robomimic {

using namespace exporting::script;

// reward, episode_start and first are checked and otherwise unused by a stateless method.
void stateless_methods(Writer& W) {
  W.line(0, "def initial_state(self, batch: int) -> Dict[str, Tensor]:");
  W.line(1, "if batch < 1:");
  W.line(2, fail("initial_state(batch)", "a batch >= 1", "str(batch)"));
  W.line(1, "state: Dict[str, Tensor] = {}");
  W.line(1, "return state");
  W.blank();
}

namespace {

std::string cql_source(const CqlActorImpl& actor, const CqlOptions& o) {
  const std::string A = std::to_string(o.action_dim);
  Writer W(actor);
  step_input_check_method(W, o.observations);
  obs_encoder_methods(W, "_features", "mlp.encoder", o.encoder());
  stateless_methods(W);
  W.line(0, std::string("def distribution(self, ") + kStepArgs + ") -> Tuple[Dict[str, Tensor], Dict[str, Tensor]]:");
  W.line(1, "B = self._check_inputs(obs, reward, episode_start, first)");
  W.line(1, "# cql.cpp CqlActor: the tanh-Gaussian's mean (clamped) and std (exp, clamped) before the tanh.");
  obs_mlp_lines(W, 1, "out", "self._features(obs)", "mlp");
  W.line(1, "mean = out.narrow(-1, 0, " + A + ").clamp(" + num(-o.mean_limit) + ", " + num(o.mean_limit) + ")");
  W.line(1, "std = torch.exp(out.narrow(-1, " + A + ", " + A + ")).clamp(" + num(o.std_min) + ", " + num(o.std_max) + ")");
  W.line(1, "params: Dict[str, Tensor] = {\"mean\": mean, \"std\": std}");
  W.line(1, "return params, state");
  W.blank();
  W.line(0, "def action_of(self, params: Dict[str, Tensor]) -> Tensor:");
  W.line(1, "# The greedy action: tanh(mean), as the native evaluation.");
  W.line(1, "return torch.tanh(params[\"mean\"])");
  W.blank();
  W.line(0, std::string("def forward(self, ") + kStepArgs + ") -> Tuple[Tensor, Dict[str, Tensor]]:");
  W.line(1, "params, new_state = self.distribution(obs, reward, episode_start, first, state)");
  W.line(1, "return self.action_of(params), new_state");
  W.blank();
  return W.str();
}

}  // namespace

BaselineScript cql_script(const Cql& cql) {
  const auto actor = cql.actor();
  const auto& o = cql.options();
  BaselineScript s;
  s.method = "cql";
  s.source = cql_source(*actor, o);
  s.weights = {{"", actor.get()}};
  s.observations = o.observations;
  s.action = models::ActionSpec{false, 0, o.action_dim};
  s.default_preset = "manip";
  s.options_json = exporting::fields_json(o);
  s.evaluation_json = core::JsonLine().add("action", "tanh(mean)").str();
  return s;
}

}  // namespace cec::baselines::robomimic
