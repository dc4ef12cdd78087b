// BCQ: VAE action sampler, critic ensemble with its min/max target, and its evaluation policy.
#include "cec/baselines/robomimic/bcq.h"

#include <cmath>

#include "cec/baselines/robomimic/sampling.h"
#include "cec/core/error.h"
#include "models/seeded_init.h"

namespace cec::baselines::robomimic {

void validate(const BcqOptions& o, const std::string& where) {
  validate(o.encoder(), where);
  require_int(where, "action_dim", o.action_dim, 1);
  require_widths(where, "critic_layers", o.critic_layers);
  require_int(where, "num_critics", o.num_critics, 1);
  require_real(where, "ensemble_lambda", o.ensemble_lambda, 0.0, 1.0, false);
  require_widths(where, "vae_layers", o.vae_layers);
  require_int(where, "latent_dim", o.latent_dim, 1);
  require_real(where, "kl_weight", o.kl_weight, 0.0, 1e6, false);
  require_real(where, "lr_critic", o.lr_critic, 0.0, 1.0, true);
  require_real(where, "lr_vae", o.lr_vae, 0.0, 1.0, true);
  require_real(where, "gamma", o.gamma, 0.0, 1.0, false);
  require_real(where, "tau", o.tau, 0.0, 1.0, true);
  require_int(where, "target_samples", o.target_samples, 1);
  require_int(where, "eval_samples", o.eval_samples, 1);
  require_int(where, "batch", o.batch, 1);
  require_int(where, "prior_modes", o.prior_modes, 1);
  require_widths(where, "prior_layers", o.prior_layers);
}

// robomimic's models/vae_nets.py, its GMM-prior KL: the single-sample estimate
// log N(z; mu_z, sigma_z^2) - log sum_k w_k N(z; mu_k, sigma_k^2).
torch::Tensor diag_gaussian_log_prob(const torch::Tensor& mu, const torch::Tensor& logvar, const torch::Tensor& z) {
  const double log_2pi = std::log(2.0 * M_PI);
  return (-0.5 * (log_2pi + logvar + (z - mu).pow(2) * torch::exp(-logvar))).sum(-1);
}

torch::Tensor gmm_log_prob(const GmmPriorParams& p, const torch::Tensor& z) {
  const auto per_mode = diag_gaussian_log_prob(p.means, p.logvars, z.unsqueeze(1));  // [N, K]
  return torch::logsumexp(p.log_weights + per_mode, 1);
}

torch::Tensor gmm_kl_estimate(const torch::Tensor& mu, const torch::Tensor& logvar, const torch::Tensor& z,
                              const GmmPriorParams& prior) {
  return diag_gaussian_log_prob(mu, logvar, z) - gmm_log_prob(prior, z);
}

torch::Tensor sample_gmm_prior(const GmmPriorParams& p, const torch::Tensor& noise_nsw) {
  const int64_t l = p.means.size(2), k = p.means.size(1);
  check(noise_nsw.dim() == 3 && noise_nsw.size(2) == l + 1 && noise_nsw.size(0) == p.means.size(0),
        "sample_gmm_prior: noise must be [N, S, latent_dim + 1]");
  const int64_t n = noise_nsw.size(0), s = noise_nsw.size(1);
  // k ~ Categorical(w) by the inverse CDF at u = Phi(x) ~ U(0, 1); the last mode also takes the
  // u the rounding of the cumulative weights leaves above their sum.
  const auto u = 0.5 * (1.0 + torch::erf(noise_nsw.select(2, l) * M_SQRT1_2));  // [N, S]
  const auto cdf = torch::cumsum(torch::exp(p.log_weights), 1);                  // [N, K]
  const auto mode = (u.unsqueeze(2) >= cdf.unsqueeze(1)).sum(2).clamp_max(k - 1);  // [N, S]
  const auto idx = mode.unsqueeze(2).expand({n, s, l});
  const auto mu = p.means.gather(1, idx), logvar = p.logvars.gather(1, idx);  // [N, S, L]
  return mu + torch::exp(0.5 * logvar) * noise_nsw.narrow(2, 0, l);
}

BcqVaeImpl::BcqVaeImpl(const BcqOptions& o) : latent_dim_(o.latent_dim) {
  encoder_ = register_module("encoder", ObsMlp(o.encoder(), o.action_dim, o.vae_layers, 2 * o.latent_dim));
  decoder_ = register_module("decoder", ObsMlp(o.encoder(), o.latent_dim, o.vae_layers, o.action_dim));
  if (o.gmm_prior()) {
    // robomimic's paper configs: MH low-dim's prior is obs-conditioned, a GMM of 10 modes with
    // learned weights and an MLP (1024, 1024). Output layout: K x L means, K x L log-variances,
    // K logits.
    modes_ = o.prior_modes;
    learn_weights_ = o.prior_learn_weights;
    const int64_t out = 2 * modes_ * latent_dim_ + (learn_weights_ ? modes_ : 0);
    prior_ = register_module("prior", ObsMlp(o.encoder(), 0, o.prior_layers, out));
  }
}

std::pair<torch::Tensor, torch::Tensor> BcqVaeImpl::encode(const ObsMap& obs, const torch::Tensor& actions,
                                                           core::Rng* rng) {
  const auto out = encoder_->forward(obs, actions, rng);
  auto logvar = out.narrow(-1, latent_dim_, latent_dim_);
  if (prior_) logvar = logvar.clamp(kBcqLogvarMin, kBcqLogvarMax);  // as robomimic's vae_nets.py
  return {out.narrow(-1, 0, latent_dim_), logvar};
}

GmmPriorParams BcqVaeImpl::prior(const ObsMap& obs, core::Rng* rng) {
  check(static_cast<bool>(prior_), "BcqVae::prior: the VAE has no GMM prior (prior: gaussian)");
  const auto out = prior_->forward(obs, torch::Tensor(), rng);
  const int64_t n = out.size(0), kl = modes_ * latent_dim_;
  GmmPriorParams p;
  p.means = out.narrow(1, 0, kl).reshape({n, modes_, latent_dim_});
  p.logvars = out.narrow(1, kl, kl).reshape({n, modes_, latent_dim_}).clamp(kBcqLogvarMin, kBcqLogvarMax);
  p.log_weights = learn_weights_ ? torch::log_softmax(out.narrow(1, 2 * kl, modes_), 1)
                                 : torch::full({n, modes_}, -std::log(static_cast<double>(modes_)), out.options());
  return p;
}

torch::Tensor BcqVaeImpl::prior_latents(const ObsMap& obs_n, const torch::Tensor& noise_nsw, core::Rng* rng) {
  if (!prior_) return noise_nsw;
  return sample_gmm_prior(prior(obs_n, rng), noise_nsw);
}

torch::Tensor BcqVaeImpl::decode(const ObsMap& obs, const torch::Tensor& z, core::Rng* rng) {
  return torch::tanh(decoder_->forward(obs, z, rng));
}

torch::Tensor decode_proposals(BcqVae& vae, const ObsMap& obs_n, const torch::Tensor& z_nsl, core::Rng* rng) {
  const int64_t n = z_nsl.size(0), s = z_nsl.size(1);
  const auto a = vae->decode(repeat_rows(obs_n, s), z_nsl.reshape({n * s, z_nsl.size(2)}), rng);
  return a.view({n, s, a.size(-1)});
}

torch::Tensor bcq_critic_target(std::vector<ObsMlp>& target_critics, const ObsMap& next_obs,
                                const torch::Tensor& next_actions_bsa, const torch::Tensor& rewards,
                                const torch::Tensor& dones, double lambda, double gamma, core::Rng* rng) {
  torch::NoGradGuard no_grad;
  const int64_t b = next_actions_bsa.size(0), s = next_actions_bsa.size(1);
  const auto obs_rep = repeat_rows(next_obs, s);
  const auto a = next_actions_bsa.reshape({b * s, next_actions_bsa.size(2)});
  torch::Tensor lo, hi;  // min and max over the ensemble, [B, S]
  for (auto& q : target_critics) {
    const auto q_bs = q->forward(obs_rep, a, rng).view({b, s});
    lo = lo.defined() ? torch::min(lo, q_bs) : q_bs;
    hi = hi.defined() ? torch::max(hi, q_bs) : q_bs;
  }
  const auto v_bs = lambda * lo + (1.0 - lambda) * hi;
  return rewards + (1.0 - dones) * gamma * std::get<0>(v_bs.max(1));
}

torch::Tensor bcq_eval_latents(std::vector<core::Rng>& rngs, int64_t samples, int64_t noise_dim) {
  std::vector<torch::Tensor> z;
  for (auto& rng : rngs) z.push_back(torch::randn({1, samples, noise_dim}, torch_generator(rng)));
  return torch::cat(z, 0);
}

torch::Tensor best_proposal(ObsMlp& q1, const ObsMap& obs_n, const torch::Tensor& proposals_nsa, core::Rng* rng) {
  torch::NoGradGuard no_grad;
  const int64_t n = proposals_nsa.size(0), s = proposals_nsa.size(1), a_dim = proposals_nsa.size(2);
  const auto q_ns = q1->forward(repeat_rows(obs_n, s), proposals_nsa.reshape({n * s, a_dim}), rng).view({n, s});
  const auto best = q_ns.argmax(1).view({n, 1, 1}).expand({n, 1, a_dim});
  return proposals_nsa.gather(1, best).squeeze(1);
}

namespace {

ObsMlp make_critic(const BcqOptions& o) { return ObsMlp(o.encoder(), o.action_dim, o.critic_layers, 1); }

// The configured keys of an evaluator observation (the env may provide more).
ObsMap select_keys(const std::map<std::string, torch::Tensor>& obs_r, const std::vector<core::ObsSpec>& keys) {
  ObsMap out;
  for (const auto& k : keys) {
    const auto it = obs_r.find(k.key);
    if (it != obs_r.end()) out[k.key] = it->second;
  }
  return out;
}

class BcqEvalPolicy : public eval::EvalPolicy {
 public:
  BcqEvalPolicy(BcqVae vae, ObsMlp q1, BcqOptions options, EvalSettings settings)
      : vae_(std::move(vae)), q1_(std::move(q1)), options_(std::move(options)), settings_(std::move(settings)) {
    vae_->eval();
    q1_->eval();
  }

  void begin(int64_t runs, int64_t first_run) override { rngs_ = eval::run_rngs(settings_.seed, runs, first_run); }

  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor&) override {
    torch::NoGradGuard no_grad;
    const auto noise = bcq_eval_latents(rngs_, options_.eval_samples, options_.noise_dim());
    const auto obs = select_keys(obs_r, options_.observations);
    const auto proposals = decode_proposals(vae_, obs, vae_->prior_latents(obs, noise, nullptr), nullptr);
    return best_proposal(q1_, obs, proposals, nullptr);
  }

  std::string name() const override { return settings_.label.empty() ? "bcq" : settings_.label; }

 private:
  BcqVae vae_;
  ObsMlp q1_;
  BcqOptions options_;
  EvalSettings settings_;
  std::vector<core::Rng> rngs_;
};

}  // namespace

Bcq::Bcq(const BcqOptions& options, uint64_t init_seed) : options_(options), init_seed_(init_seed) {
  models::seeded_init(init_seed, [&] {
    vae_ = BcqVae(options_);
    for (int64_t i = 0; i < options_.num_critics; ++i) {
      critics_.push_back(make_critic(options_));
      targets_.push_back(make_critic(options_));
    }
    return 0;
  });
  for (size_t i = 0; i < critics_.size(); ++i) hard_copy(*targets_[i], *critics_[i]);
  vae_optimizer_ = std::make_unique<torch::optim::Adam>(vae_->parameters(), torch::optim::AdamOptions(options_.lr_vae));
  for (auto& c : critics_)
    critic_optimizers_.push_back(
        std::make_unique<torch::optim::Adam>(c->parameters(), torch::optim::AdamOptions(options_.lr_critic)));
}

void Bcq::prepare(const std::vector<Trajectory>& data) {
  check_data(data, options_.observations, options_.action_dim, /*transitions=*/true, "bcq");
}

std::map<std::string, double> Bcq::update(const std::vector<Trajectory>& data, core::Rng& rng) {
  return update_on(sample_transitions(data, options_.batch, rng), rng);
}

std::map<std::string, double> Bcq::update_on(const TransitionBatch& batch, core::Rng& rng) {
  const auto& o = options_;
  auto gen = torch_generator(rng);
  vae_->train();
  for (auto& c : critics_) c->train();
  for (auto& t : targets_) t->train();
  std::map<std::string, double> metrics;

  // 1. VAE: reconstruction + beta * KL(q(z | s, a) || p(z | s)): analytic against N(0, I), the
  // single-sample estimate at the reparameterised z against the GMM prior (robomimic's
  // vae_nets.py; the prior's parameters are in vae_ and step with its optimiser).
  const auto [mu, logvar] = vae_->encode(batch.obs, batch.actions, &rng);
  const auto z = mu + torch::exp(0.5 * logvar) * torch::randn(mu.sizes(), gen);
  const auto recon_loss = torch::mse_loss(vae_->decode(batch.obs, z, &rng), batch.actions);
  const auto kl = vae_->gmm() ? gmm_kl_estimate(mu, logvar, z, vae_->prior(batch.obs, &rng)).mean()
                              : (-0.5 * (1.0 + logvar - mu.pow(2) - logvar.exp()).sum(1)).mean();
  const auto vae_loss = recon_loss + o.kl_weight * kl;
  check_finite(vae_loss, "VAE loss", "bcq");
  vae_optimizer_->zero_grad();
  vae_loss.backward();
  vae_optimizer_->step();
  metrics["vae_loss"] = vae_loss.item<double>();
  metrics["recon_loss"] = recon_loss.item<double>();
  metrics["kl"] = kl.item<double>();

  // 2. Critics, on targets from the updated VAE in eval mode.
  torch::Tensor y;
  {
    torch::NoGradGuard no_grad;
    vae_->eval();
    const int64_t b = batch.actions.size(0);
    // As robomimic's algo/bcq.py: the decoder takes z from the prior (gmm: drawn at s').
    const auto noise = torch::randn({b, o.target_samples, o.noise_dim()}, gen);
    const auto next_actions = decode_proposals(vae_, batch.next_obs, vae_->prior_latents(batch.next_obs, noise, &rng), &rng);
    vae_->train();
    y = bcq_critic_target(targets_, batch.next_obs, next_actions, batch.rewards, batch.dones, o.ensemble_lambda,
                          o.gamma, &rng);
  }
  std::vector<torch::Tensor> losses;
  for (auto& c : critics_) losses.push_back(torch::mse_loss(c->forward(batch.obs, batch.actions, &rng).squeeze(-1), y));
  for (size_t i = 0; i < losses.size(); ++i) check_finite(losses[i], "critic" + std::to_string(i) + " loss", "bcq");
  double total = metrics["vae_loss"];
  for (size_t i = 0; i < losses.size(); ++i) {
    critic_optimizers_[i]->zero_grad();
    losses[i].backward();
    critic_optimizers_[i]->step();
    metrics["critic" + std::to_string(i) + "_loss"] = losses[i].item<double>();
    total += metrics["critic" + std::to_string(i) + "_loss"];
  }
  metrics["q_target"] = y.mean().item<double>();
  metrics["loss"] = total;

  // 4. Soft target update (3, the perturbation actor, is disabled for MH).
  for (size_t i = 0; i < critics_.size(); ++i) soft_update(*targets_[i], *critics_[i], o.tau);
  return metrics;
}

void Bcq::save(torch::serialize::OutputArchive& archive) const {
  write_module(archive, "vae", *vae_);
  write_optimizer(archive, "optimizer_vae", *vae_optimizer_);
  for (size_t i = 0; i < critics_.size(); ++i) {
    const auto n = std::to_string(i);
    write_module(archive, "critic" + n, *critics_[i]);
    write_module(archive, "critic_target" + n, *targets_[i]);
    write_optimizer(archive, "optimizer_critic" + n, *critic_optimizers_[i]);
  }
}

void Bcq::load(torch::serialize::InputArchive& archive) {
  read_module(archive, "vae", *vae_);
  read_optimizer(archive, "optimizer_vae", *vae_optimizer_);
  for (size_t i = 0; i < critics_.size(); ++i) {
    const auto n = std::to_string(i);
    read_module(archive, "critic" + n, *critics_[i]);
    read_module(archive, "critic_target" + n, *targets_[i]);
    read_optimizer(archive, "optimizer_critic" + n, *critic_optimizers_[i]);
  }
}

std::unique_ptr<eval::EvalPolicy> Bcq::make_eval_policy(const EvalSettings& settings) const {
  auto [vae, q1] = models::seeded_init(init_seed_, [&] { return std::make_pair(BcqVae(options_), make_critic(options_)); });
  hard_copy(*vae, *vae_);
  hard_copy(*q1, *critics_.front());
  return std::make_unique<BcqEvalPolicy>(vae, q1, options_, settings);
}

std::unique_ptr<Algorithm> make_bcq(const BcqOptions& options, uint64_t init_seed) {
  validate(options, "bcq");
  return std::make_unique<Bcq>(options, init_seed);
}

}  // namespace cec::baselines::robomimic
