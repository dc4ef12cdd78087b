// CQL, robomimic's SAC-based variant with the Lagrange weight (algo/cql.py): a tanh-Gaussian
// actor with automatic entropy tuning (target -|A|), 2 critics + targets with a deterministic
// backup, and per critic the conservative term alpha' (min_q_weight (mean logsumexp over 10
// uniform, 10 current-policy and 10 next-policy actions at s - mean Q(s, a)) - target_q_gap).
// Update order per batch: actor and alpha, then the Lagrange weight and the critics.
//
// The actor's std is exp(output) clamped to [0.007, 7.5] (robomimic's std_activation "exp" and
// std_limits); robomimic's init_std 0.3 only scales its softplus activation, so with "exp" it has
// no effect and is not an option here.
#pragma once
#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "cec/baselines/algorithm.h"
#include "cec/baselines/robomimic/obs_encoder.h"

namespace cec::baselines::robomimic {

// The method's name: `method:` in configs, its config section, its runs' and exports' method.
inline constexpr const char* kCqlMethod = "cql";

struct CqlOptions {
  std::vector<core::ObsSpec> observations = lift_low_dim_observations();
  models::ResNetSpatialSoftmaxOptions camera;  // for 3-D keys (image setting)
  int64_t action_dim = 7;
  std::vector<int64_t> actor_layers = {300, 400};
  std::vector<int64_t> critic_layers = {300, 400};
  int64_t num_critics = 2;
  double last_layer_init = 1e-3;  // actor output layer weights and biases ~ U(-x, x)
  double mean_limit = 9.0;        // pre-tanh means clamped to (-x, x)
  double std_min = 0.007;
  double std_max = 7.5;
  double lr_actor = 3e-4;   // low-dim (image: 1e-4); also the entropy temperature's Adam
  double lr_critic = 1e-3;  // also the Lagrange weight's Adam
  double gamma = 0.99;
  double tau = 5e-3;  // soft target update after each critic step
  int64_t cql_samples = 10;    // N of each of the uniform, current-policy and next-policy sets
  double min_q_weight = 1.0;
  double target_q_gap = 5.0;   // tau_gap of the Lagrange dual
  int64_t batch = 1024;        // low-dim paper (image: 8); CPU configs use 256

  template <class V>
  void fields(V& v) {
    v("observations", observations);
    v("camera", camera);
    v("action_dim", action_dim);
    v("actor_layers", actor_layers);
    v("critic_layers", critic_layers);
    v("num_critics", num_critics);
    v("last_layer_init", last_layer_init);
    v("mean_limit", mean_limit);
    v("std_min", std_min);
    v("std_max", std_max);
    v("lr_actor", lr_actor);
    v("lr_critic", lr_critic);
    v("gamma", gamma);
    v("tau", tau);
    v("cql_samples", cql_samples);
    v("min_q_weight", min_q_weight);
    v("target_q_gap", target_q_gap);
    v("batch", batch);
  }
  RoboObsEncoderOptions encoder() const { return {observations, camera}; }
};

// cec::InputError naming `where` and the key for any value out of range.
void validate(const CqlOptions& options, const std::string& where);

// The actor's Gaussian before the tanh: mean clamped to (-mean_limit, mean_limit), std as above.
struct TanhGaussian {
  torch::Tensor mean, std;  // [N, A]
};

// An action a = tanh(u), u = mean + std * eps, and log pi(a) = sum_j [log N(u_j; mean_j, std_j)
// - log(1 - a_j^2 + 1e-6)] (robomimic's TanhWrappedDistribution with the pre-tanh value).
struct TanhSample {
  torch::Tensor action;    // [..., A]
  torch::Tensor log_prob;  // [...]
};

class CqlActorImpl : public torch::nn::Module {
 public:
  explicit CqlActorImpl(const CqlOptions& options);
  TanhGaussian forward(const ObsMap& obs, core::Rng* rng);
  ObsMlp mlp() const { return mlp_; }

 private:
  ObsMlp mlp_{nullptr};
  double mean_limit_, std_min_, std_max_;
};
TORCH_MODULE(CqlActor);

// dist [N, A] and eps [N, A] or [N, S, A] (S samples per row) -> a sample of the same shape.
TanhSample tanh_sample(const TanhGaussian& dist, const torch::Tensor& eps);

// The random draws of one update (all standard normal except rand_actions ~ U[-1, 1]).
struct CqlDraws {
  torch::Tensor eps_actor;     // [B, A]: the actor loss's reparameterised action at s
  torch::Tensor eps_backup;    // [B, A]: a' ~ pi(s') of the TD target
  torch::Tensor rand_actions;  // [B, N, A]
  torch::Tensor eps_current;   // [B, N, A]: a_cur ~ pi(s)
  torch::Tensor eps_next;      // [B, N, A]: a_next ~ pi(s')
};

class Cql : public Algorithm {
 public:
  // Builds the networks inside models::seeded_init(init_seed, ...), targets as hard copies;
  // options must be valid.
  Cql(const CqlOptions& options, uint64_t init_seed);

  std::string method() const override { return kCqlMethod; }
  void prepare(const std::vector<Trajectory>& data) override;
  // Metrics: loss (actor loss + the critics' losses), actor_loss, alpha (before its step),
  // alpha_loss, log_prob (mean of the actor-loss sample), alpha_prime (the Lagrange weight the
  // critic losses used), alpha_prime_loss, q_target (mean y), and per critic i: critic<i>_loss,
  // td<i>_loss, cql_gap<i> = min_q_weight (mean logsumexp - mean Q(s, a)) - target_q_gap.
  // A non-finite loss throws before the steps it drives (the actor step of the same update may
  // already be done when a critic loss is not finite).
  std::map<std::string, double> update(const std::vector<Trajectory>& data, core::Rng& rng) override;
  // Entries: actor, critic<i>, critic_target<i>, log_alpha, log_alpha_prime, optimizer_actor,
  // optimizer_alpha, optimizer_alpha_prime, optimizer_critic<i>.
  void save(torch::serialize::OutputArchive& archive) const override;
  void load(torch::serialize::InputArchive& archive) override;
  // A snapshot of the actor. greedy: tanh(mean); otherwise a sample drawn from run r's generator.
  std::unique_ptr<eval::EvalPolicy> make_eval_policy(const EvalSettings& settings) const override;
  int64_t samples_per_update(const std::vector<Trajectory>&) const override { return options_.batch; }

  CqlDraws draw(int64_t batch, core::Rng& rng) const;
  // The update on a given batch with given draws (camera crops from rng).
  std::map<std::string, double> update_on(const TransitionBatch& batch, const CqlDraws& draws, core::Rng& rng);

  CqlActor actor() const { return actor_; }
  std::vector<ObsMlp>& critics() { return critics_; }
  std::vector<ObsMlp>& target_critics() { return targets_; }
  torch::Tensor log_alpha() const { return log_alpha_; }              // [1], shares storage
  torch::Tensor log_alpha_prime() const { return log_alpha_prime_; }  // [1], shares storage
  const CqlOptions& options() const { return options_; }

 private:
  CqlOptions options_;
  uint64_t init_seed_;
  CqlActor actor_{nullptr};
  std::vector<ObsMlp> critics_, targets_;
  torch::Tensor log_alpha_, log_alpha_prime_;
  std::unique_ptr<torch::optim::Adam> actor_optimizer_, alpha_optimizer_, alpha_prime_optimizer_;
  std::vector<std::unique_ptr<torch::optim::Adam>> critic_optimizers_;
};

// validate(options, "cql"), then the algorithm.
std::unique_ptr<Algorithm> make_cql(const CqlOptions& options, uint64_t init_seed);

}  // namespace cec::baselines::robomimic
