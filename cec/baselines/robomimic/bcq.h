// BCQ, robomimic's variant for the MH datasets (algo/bcq.py): a conditional VAE that samples
// dataset-like actions (prior N(0, I) as in the image setting, or MH low-dim's learned
// obs-conditioned GMM prior: `prior: gmm`), an ensemble of 2 critics with targets regressed on
// y = r + (1 - done) gamma max_j [lambda min_i Q'_i + (1 - lambda) max_i Q'_i](s', a'_j) over 10
// VAE proposals, and evaluation by the best of 100 proposals under Q_1. No perturbation actor:
// robomimic disables it for the MH datasets, so it is left out.
#pragma once
#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "cec/baselines/algorithm.h"
#include "cec/core/enum_names.h"
#include "cec/baselines/robomimic/obs_encoder.h"

namespace cec::baselines::robomimic {

// The method's name: `method:` in configs, its config section, its runs' and exports' method.
inline constexpr const char* kBcqMethod = "bcq";

// The VAE's prior: N(0, I) ("gaussian") or a state-conditioned mixture ("gmm"), BcqOptions::prior.
enum class BcqPrior { kGaussian, kGmm };

struct BcqOptions {
  std::vector<core::ObsSpec> observations = lift_low_dim_observations();
  models::ResNetSpatialSoftmaxOptions camera;  // for 3-D keys (image setting)
  int64_t action_dim = 7;
  // Critic MLP widths: MH low-dim and image (robomimic's default is (300, 400)); CPU configs use
  // (256, 256).
  std::vector<int64_t> critic_layers = {1024, 1024};
  int64_t num_critics = 2;
  double ensemble_lambda = 0.75;  // weight of the min over critics in the target (the rest: max)
  // VAE encoder and decoder MLP widths: MH low-dim and image; CPU configs use (256, 256).
  std::vector<int64_t> vae_layers = {1024, 1024};
  int64_t latent_dim = 14;  // 2 |A|
  double kl_weight = 0.5;   // MH low-dim (with its GMM prior); image: 0.05
  double lr_critic = 1e-4;
  double lr_vae = 1e-4;
  double gamma = 0.99;
  double tau = 5e-4;              // soft target update after the critic step
  int64_t target_samples = 10;    // VAE proposals per next state in the critic target
  int64_t eval_samples = 100;     // VAE proposals per state at evaluation (num_action_samples_rollout)
  int64_t batch = 100;            // transitions per update, low-dim (image: 16)
  // The VAE's prior (robomimic's paper configs for MH low-dim / MH image): "gaussian" = N(0, I)
  // (MH image; the default), "gmm" = p(z | s) = sum_k w_k(s) N(mu_k(s), sigma_k(s)^2), an MLP on
  // the observation (its own encoder, like every network) with prior_modes modes, trained with the
  // VAE by its optimiser. MH low-dim: gmm, 10 modes, learned weights, (1024, 1024).
  BcqPrior prior = BcqPrior::kGaussian;
  int64_t prior_modes = 10;
  std::vector<int64_t> prior_layers = {1024, 1024};
  bool prior_learn_weights = true;  // false: uniform weights 1 / prior_modes

  template <class V>
  void fields(V& v) {
    v("observations", observations);
    v("camera", camera);
    v("action_dim", action_dim);
    v("critic_layers", critic_layers);
    v("num_critics", num_critics);
    v("ensemble_lambda", ensemble_lambda);
    v("vae_layers", vae_layers);
    v("latent_dim", latent_dim);
    v("kl_weight", kl_weight);
    v("lr_critic", lr_critic);
    v("lr_vae", lr_vae);
    v("gamma", gamma);
    v("tau", tau);
    v("target_samples", target_samples);
    v("eval_samples", eval_samples);
    v("batch", batch);
    v("prior", prior);
    v("prior_modes", prior_modes);
    v("prior_layers", prior_layers);
    v("prior_learn_weights", prior_learn_weights);
  }
  bool gmm_prior() const { return prior == BcqPrior::kGmm; }
  // Standard-normal noise values per prior latent draw: latent_dim (gaussian), latent_dim + 1
  // (gmm: the extra one picks the mode, see sample_gmm_prior).
  int64_t noise_dim() const { return latent_dim + (gmm_prior() ? 1 : 0); }
  RoboObsEncoderOptions encoder() const { return {observations, camera}; }
};

// cec::InputError naming `where` and the key for any value out of range.
void validate(const BcqOptions& options, const std::string& where);

// robomimic's log-variance clamp of the GMM-prior VAE (models/vae_nets.py: log-variances clamped
// to [-8, 30]), applied to the encoder's and the prior's log-variances with prior: gmm.
constexpr double kBcqLogvarMin = -8.0, kBcqLogvarMax = 30.0;

// The GMM prior's parameters for N observations: K modes of an L-D diagonal Gaussian.
struct GmmPriorParams {
  torch::Tensor means;        // [N, K, L]
  torch::Tensor logvars;      // [N, K, L], clamped to [kBcqLogvarMin, kBcqLogvarMax]
  torch::Tensor log_weights;  // [N, K], log_softmax of the logits (or log 1/K when not learned)
};

// log N(z; mu, exp(logvar)) summed over the last dim: mu, logvar, z [N, L] -> [N].
torch::Tensor diag_gaussian_log_prob(const torch::Tensor& mu, const torch::Tensor& logvar, const torch::Tensor& z);
// log sum_k w_k N(z; mu_k, sigma_k^2): z [N, L] -> [N] (log-sum-exp over the modes).
torch::Tensor gmm_log_prob(const GmmPriorParams& prior, const torch::Tensor& z);
// The single-sample KL estimate of the GMM-prior VAE, per row: log q(z | s, a) - log p(z | s) at
// the (reparameterised) sample z: mu, logvar, z [N, L] -> [N].
torch::Tensor gmm_kl_estimate(const torch::Tensor& mu, const torch::Tensor& logvar, const torch::Tensor& z,
                              const GmmPriorParams& prior);
// Draws from the prior of each row: noise [N, S, L + 1] standard normal -> z [N, S, L]. The mode of
// draw (n, s) is the inverse CDF of the weights at u = Phi(noise[n, s, L]) (the first k with
// u < w_1 + ... + w_k; k ~ Categorical(w)), then z = mu_k + sigma_k * noise[n, s, :L]. Not clipped
// (robomimic's latent_clip = None). One standard-normal tensor carries both draws, so an exported
// BCQ's forward_noise() takes the same noise as the native policy.
torch::Tensor sample_gmm_prior(const GmmPriorParams& prior, const torch::Tensor& noise_nsw);

// The conditional VAE: encoder MLP([feat(s), a]) -> (mu_z, log sigma_z^2), decoder
// MLP([feat(s), z]) -> tanh -> a_hat, each with its own observation encoder; with prior: gmm also
// the prior MLP(feat(s)) -> K means, K log-variances (K x L each) and, with prior_learn_weights,
// K logits (module "prior", registered last).
class BcqVaeImpl : public torch::nn::Module {
 public:
  explicit BcqVaeImpl(const BcqOptions& options);
  // obs [N, ...], actions [N, A] -> (mu [N, L], logvar [N, L]); logvar clamped with prior: gmm.
  std::pair<torch::Tensor, torch::Tensor> encode(const ObsMap& obs, const torch::Tensor& actions, core::Rng* rng);
  // obs [N, ...], z [N, L] -> actions [N, A] in (-1, 1).
  torch::Tensor decode(const ObsMap& obs, const torch::Tensor& z, core::Rng* rng);
  // prior: gmm only: the prior's parameters at obs [N, ...].
  GmmPriorParams prior(const ObsMap& obs, core::Rng* rng);
  // Prior latents from standard-normal noise [N, S, noise_dim]: the noise itself (gaussian) or
  // sample_gmm_prior(prior(obs_n), noise) (gmm). -> [N, S, L].
  torch::Tensor prior_latents(const ObsMap& obs_n, const torch::Tensor& noise_nsw, core::Rng* rng);
  int64_t latent_dim() const { return latent_dim_; }
  bool gmm() const { return static_cast<bool>(prior_); }

 private:
  ObsMlp encoder_{nullptr}, decoder_{nullptr}, prior_{nullptr};
  int64_t latent_dim_, modes_ = 0;
  bool learn_weights_ = true;
};
TORCH_MODULE(BcqVae);

// Proposals decoded from prior latents: obs_n [N, ...], z_nsl [N, S, L] -> [N, S, A].
torch::Tensor decode_proposals(BcqVae& vae, const ObsMap& obs_n, const torch::Tensor& z_nsl, core::Rng* rng);

// The critic target: next_actions_bsa [B, S, A] scored by every target critic at s';
// v_bs = lambda min_i Q'_i + (1 - lambda) max_i Q'_i; y_b = r_b + (1 - done_b) gamma max_s v_bs. [B].
torch::Tensor bcq_critic_target(std::vector<ObsMlp>& target_critics, const ObsMap& next_obs,
                                const torch::Tensor& next_actions_bsa, const torch::Tensor& rewards,
                                const torch::Tensor& dones, double lambda, double gamma, core::Rng* rng);

// The prior noise of one evaluation step, one [samples, noise_dim] standard-normal block per run
// from that run's generator (advancing it): [runs, samples, noise_dim] (noise_dim: BcqOptions::
// noise_dim(), the latents themselves for prior: gaussian). The evaluation policy draws its noise
// with this; an exported BCQ's forward_noise() takes it as its noise input.
torch::Tensor bcq_eval_latents(std::vector<core::Rng>& rngs, int64_t samples, int64_t noise_dim);
// The proposal with the highest Q_1(s, a): obs_n [N, ...], proposals_nsa [N, S, A] -> [N, A].
torch::Tensor best_proposal(ObsMlp& q1, const ObsMap& obs_n, const torch::Tensor& proposals_nsa, core::Rng* rng);

class Bcq : public Algorithm {
 public:
  // Builds the networks inside models::seeded_init(init_seed, ...), targets as hard copies;
  // options must be valid.
  Bcq(const BcqOptions& options, uint64_t init_seed);

  std::string method() const override { return kBcqMethod; }
  void prepare(const std::vector<Trajectory>& data) override;
  // Per batch: the VAE step, then every critic on the target computed with the VAE in eval mode,
  // then the soft target update. Metrics: loss (VAE loss + the critics' losses), vae_loss,
  // recon_loss, kl, critic<i>_loss, q_target (mean y). A non-finite loss throws before the step
  // of the network it drives (the VAE step of the same update may already be done).
  std::map<std::string, double> update(const std::vector<Trajectory>& data, core::Rng& rng) override;
  // Entries: vae (with prior: gmm, its prior too), critic<i>, critic_target<i>, optimizer_vae (the
  // VAE's and the prior's parameters), optimizer_critic<i>.
  void save(torch::serialize::OutputArchive& archive) const override;
  void load(torch::serialize::InputArchive& archive) override;
  // A snapshot of the VAE and Q_1. The action of run r: the best of eval_samples proposals, the
  // prior latents drawn (through bcq_eval_latents, then BcqVae::prior_latents) from run r's
  // generator (not clipped: robomimic's latent_clip = None).
  // greedy has no effect: BCQ has no other evaluation action.
  std::unique_ptr<eval::EvalPolicy> make_eval_policy(const EvalSettings& settings) const override;
  int64_t samples_per_update(const std::vector<Trajectory>&) const override { return options_.batch; }

  // The update on a given batch; latents (and camera crops) drawn from rng.
  std::map<std::string, double> update_on(const TransitionBatch& batch, core::Rng& rng);
  BcqVae vae() const { return vae_; }
  std::vector<ObsMlp>& critics() { return critics_; }
  std::vector<ObsMlp>& target_critics() { return targets_; }
  const BcqOptions& options() const { return options_; }

 private:
  BcqOptions options_;
  uint64_t init_seed_;
  BcqVae vae_{nullptr};
  std::vector<ObsMlp> critics_, targets_;
  std::unique_ptr<torch::optim::Adam> vae_optimizer_;
  std::vector<std::unique_ptr<torch::optim::Adam>> critic_optimizers_;
};

// validate(options, "bcq"), then the algorithm.
std::unique_ptr<Algorithm> make_bcq(const BcqOptions& options, uint64_t init_seed);

}  // namespace cec::baselines::robomimic

namespace cec::core {
template <>
struct EnumNames<baselines::robomimic::BcqPrior> {
  static std::vector<std::pair<baselines::robomimic::BcqPrior, const char*>> values() {
    return {{baselines::robomimic::BcqPrior::kGaussian, "gaussian"}, {baselines::robomimic::BcqPrior::kGmm, "gmm"}};
  }
};
}  // namespace cec::core
