// TorchScript source of the BCQ evaluation step (bcq.cpp BcqEvalPolicy): eval_samples VAE
// proposals decoded from prior latents (prior: gaussian, the noise itself; prior: gmm, drawn from
// the GMM prior at the state as bcq.cpp sample_gmm_prior does), the one Q_1 scores highest;
// stateless.
#include "cec/baselines/robomimic/robomimic_script.h"

#include <cmath>
#include <cstdio>

#include "cec/core/json.h"
#include "cec/export/options_json.h"

namespace cec::baselines::robomimic {

using namespace exporting::script;

namespace {

std::string real(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  std::string s = buf;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// Lines setting `z` [B * S, L] from `noise` [B, S, L + 1] and the prior at `obs`: bcq.cpp
// BcqVaeImpl::prior and sample_gmm_prior, op for op.
void gmm_latent_lines(Writer& W, const BcqOptions& o) {
  const std::string S = std::to_string(o.eval_samples), L = std::to_string(o.latent_dim),
                    K = std::to_string(o.prior_modes), KL = std::to_string(o.prior_modes * o.latent_dim),
                    KL2 = std::to_string(2 * o.prior_modes * o.latent_dim);
  W.line(1, "# bcq.cpp BcqVaeImpl::prior: K means, K log-variances (clamped), the mixture's log-weights.");
  obs_mlp_lines(W, 1, "p", "self._prior_features(obs)", "vae.prior");
  W.line(1, "means = p[:, 0:" + KL + "].reshape([B, " + K + ", " + L + "])");
  W.line(1, "logvars = p[:, " + KL + ":" + KL2 + "].reshape([B, " + K + ", " + L + "]).clamp(" + real(kBcqLogvarMin) +
                ", " + real(kBcqLogvarMax) + ")");
  if (o.prior_learn_weights)
    W.line(1, "log_w = torch.log_softmax(p[:, " + KL2 + ":" + std::to_string(2 * o.prior_modes * o.latent_dim + o.prior_modes) +
                  "], 1)");
  else
    W.line(1, "log_w = torch.full([B, " + K + "], " + real(-std::log(static_cast<double>(o.prior_modes))) +
                  ", dtype=" + code(kFloat32) + ", device=p.device)");
  W.line(1, "# sample_gmm_prior: the mode by the inverse CDF of the weights at Phi(noise[..., L]), then");
  W.line(1, "# z = mu_k + sigma_k * noise[..., :L].");
  W.line(1, "u = 0.5 * (1.0 + torch.erf(noise[:, :, " + L + "] * " + real(M_SQRT1_2) + "))");
  W.line(1, "cdf = torch.cumsum(torch.exp(log_w), 1)");
  W.line(1, "mode = (u.unsqueeze(2) >= cdf.unsqueeze(1)).sum(2).clamp(max=" + std::to_string(o.prior_modes - 1) + ")");
  W.line(1, "idx = mode.unsqueeze(2).expand([B, " + S + ", " + L + "])");
  W.line(1, "zs = means.gather(1, idx) + torch.exp(0.5 * logvars.gather(1, idx)) * noise[:, :, 0:" + L + "]");
  W.line(1, "z = zs.reshape([B * " + S + ", " + L + "])");
}

// W already knows the weights ("vae." and "q1.").
std::string bcq_source(Writer& W, const BcqOptions& o) {
  const std::string S = std::to_string(o.eval_samples), Z = std::to_string(o.latent_dim), A = std::to_string(o.action_dim),
                    N = std::to_string(o.noise_dim());
  step_input_check_method(W, o.observations);
  obs_encoder_methods(W, "_decoder_features", "vae.decoder.encoder", o.encoder());
  if (o.gmm_prior()) obs_encoder_methods(W, "_prior_features", "vae.prior.encoder", o.encoder());
  obs_encoder_methods(W, "_q1_features", "q1.encoder", o.encoder());
  stateless_methods(W);
  const std::string noise_spec = "a [B, " + S + ", " + N + "] float32 tensor (standard normal " +
                                 (o.gmm_prior() ? "noise: latents and the mode draw" : "latents") + ")";
  W.line(0, std::string("def forward_noise(self, ") + kStepArgs + ", noise: Tensor) -> Tuple[Tensor, Dict[str, Tensor]]:");
  W.line(1, "B = self._check_inputs(obs, reward, episode_start, first)");
  W.line(1, "if noise.shape != [B, " + S + ", " + N + "] or noise.dtype != " + code(kFloat32) + ":");
  W.line(2, fail("noise", noise_spec, "\"shape \" + str(noise.shape) + \" dtype \" + self._dtype_name(noise)", true));
  if (o.gmm_prior()) gmm_latent_lines(W, o);
  else W.line(1, "z = noise.reshape([B * " + S + ", " + Z + "])");
  W.line(1, "# bcq.cpp decode_proposals: every state repeated " + S + " times, decoded with its latents.");
  obs_mlp_lines(W, 1, "a", "torch.cat([self._decoder_features(obs).repeat_interleave(" + S + ", 0), z], -1)", "vae.decoder");
  W.line(1, "proposals = torch.tanh(a)");
  W.line(1, "# best_proposal: the proposal with the highest Q_1(s, a).");
  obs_mlp_lines(W, 1, "q", "torch.cat([self._q1_features(obs).repeat_interleave(" + S + ", 0), proposals], -1)", "q1");
  W.line(1, "best = q.view([B, " + S + "]).argmax(1).view([B, 1, 1]).expand([B, 1, " + A + "])");
  W.line(1, "return proposals.view([B, " + S + ", " + A + "]).gather(1, best).squeeze(1), state");
  W.blank();
  W.line(0, std::string("def forward(self, ") + kStepArgs + ") -> Tuple[Tensor, Dict[str, Tensor]]:");
  W.line(1, "# The latents from LibTorch's global generator (not the native per-run generators).");
  W.line(1, "noise = torch.randn([first.size(0), " + S + ", " + N + "], dtype=" + code(kFloat32) + ", device=first.device)");
  W.line(1, "return self.forward_noise(obs, reward, episode_start, first, state, noise)");
  W.blank();
  return W.str();
}

}  // namespace

BaselineScript bcq_script(Bcq& bcq) {
  const auto& o = bcq.options();
  const auto vae = bcq.vae();
  const auto& q1 = bcq.critics().front();
  Writer W;
  W.add_weights(*vae, "vae.");
  W.add_weights(*q1, "q1.");
  BaselineScript s;
  s.method = "bcq";
  s.source = bcq_source(W, o);
  s.weights = {{"vae.", vae.get()}, {"q1.", q1.get()}};
  s.observations = o.observations;
  s.action = models::ActionSpec{false, 0, o.action_dim};
  s.default_preset = "manip";
  s.options_json = exporting::fields_json(o);
  s.stochastic = true;
  s.noise_shape = {o.eval_samples, o.noise_dim()};
  s.evaluation_json =
      core::JsonLine()
          .add("action", "best of eval_samples VAE proposals under Q_1")
          .add("eval_samples", o.eval_samples)
          .add("latent_dim", o.latent_dim)
          .add("prior", core::enum_name(o.prior))
          .add("noise", o.gmm_prior()
                            ? "forward_noise(..., noise [B, eval_samples, latent_dim + 1] ~ N(0, I)): column latent_dim "
                              "picks the GMM prior's mode (inverse CDF of the weights at Phi(x)), the others are "
                              "z = mu_k + sigma_k * eps; forward() draws it with torch.randn"
                            : "forward_noise(..., noise [B, eval_samples, latent_dim] ~ N(0, I)); forward() draws it with torch.randn")
          .str();
  return s;
}

}  // namespace cec::baselines::robomimic
