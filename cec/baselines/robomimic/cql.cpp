// CQL: tanh-Gaussian actor with entropy tuning, conservative critics with the Lagrange weight.
#include "cec/baselines/robomimic/cql.h"

#include <cmath>

#include "cec/baselines/robomimic/sampling.h"
#include "cec/core/error.h"
#include "models/seeded_init.h"

namespace cec::baselines::robomimic {

void validate(const CqlOptions& o, const std::string& where) {
  validate(o.encoder(), where);
  require_int(where, "action_dim", o.action_dim, 1);
  require_widths(where, "actor_layers", o.actor_layers);
  require_widths(where, "critic_layers", o.critic_layers);
  require_int(where, "num_critics", o.num_critics, 1);
  require_real(where, "last_layer_init", o.last_layer_init, 0.0, 1e3, false);
  require_real(where, "mean_limit", o.mean_limit, 0.0, 1e6, true);
  require_real(where, "std_min", o.std_min, 0.0, 1e6, true);
  require_real(where, "std_max", o.std_max, o.std_min, 1e6, false);
  require_real(where, "lr_actor", o.lr_actor, 0.0, 1.0, true);
  require_real(where, "lr_critic", o.lr_critic, 0.0, 1.0, true);
  require_real(where, "gamma", o.gamma, 0.0, 1.0, false);
  require_real(where, "tau", o.tau, 0.0, 1.0, true);
  require_int(where, "cql_samples", o.cql_samples, 1);
  require_real(where, "min_q_weight", o.min_q_weight, 0.0, 1e6, false);
  require_real(where, "target_q_gap", o.target_q_gap, 0.0, 1e6, false);
  require_int(where, "batch", o.batch, 1);
}

CqlActorImpl::CqlActorImpl(const CqlOptions& o) : mean_limit_(o.mean_limit), std_min_(o.std_min), std_max_(o.std_max) {
  mlp_ = register_module("mlp", ObsMlp(o.encoder(), 0, o.actor_layers, 2 * o.action_dim));
  torch::NoGradGuard no_grad;
  const auto& last = mlp_->linears().back();
  last->weight.uniform_(-o.last_layer_init, o.last_layer_init);
  last->bias.uniform_(-o.last_layer_init, o.last_layer_init);
}

TanhGaussian CqlActorImpl::forward(const ObsMap& obs, core::Rng* rng) {
  const auto out = mlp_->forward(obs, torch::Tensor(), rng);
  const int64_t a = out.size(-1) / 2;
  return {out.narrow(-1, 0, a).clamp(-mean_limit_, mean_limit_),
          torch::exp(out.narrow(-1, a, a)).clamp(std_min_, std_max_)};
}

TanhSample tanh_sample(const TanhGaussian& dist, const torch::Tensor& eps) {
  const bool per_row = eps.dim() == 3;
  const auto mean = per_row ? dist.mean.unsqueeze(1) : dist.mean;
  const auto std = per_row ? dist.std.unsqueeze(1) : dist.std;
  const auto u = mean + std * eps;
  const auto a = torch::tanh(u);
  const double half_log_2pi = 0.5 * std::log(2.0 * M_PI);
  // (u - mean) / std is eps itself, up to rounding.
  const auto log_n = -0.5 * eps * eps - torch::log(std) - half_log_2pi;
  return {a, (log_n - torch::log(1.0 - a * a + 1e-6)).sum(-1)};
}

namespace {

ObsMlp make_critic(const CqlOptions& o) { return ObsMlp(o.encoder(), o.action_dim, o.critic_layers, 1); }

// Q(s, a) for S actions per state: obs_rep already repeated S times, actions [B, S, A] -> [B, S].
torch::Tensor q_of_samples(ObsMlp& q, const ObsMap& obs_rep, const torch::Tensor& actions_bsa, core::Rng* rng) {
  const int64_t b = actions_bsa.size(0), s = actions_bsa.size(1);
  return q->forward(obs_rep, actions_bsa.reshape({b * s, actions_bsa.size(2)}), rng).view({b, s});
}

class CqlEvalPolicy : public eval::EvalPolicy {
 public:
  CqlEvalPolicy(CqlActor actor, CqlOptions options, EvalSettings settings)
      : actor_(std::move(actor)), options_(std::move(options)), settings_(std::move(settings)) {
    actor_->eval();
  }

  void begin(int64_t runs, int64_t first_run) override { rngs_ = eval::run_rngs(settings_.seed, runs, first_run); }

  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor&) override {
    torch::NoGradGuard no_grad;
    ObsMap obs;
    for (const auto& k : options_.observations) {
      const auto it = obs_r.find(k.key);
      if (it != obs_r.end()) obs[k.key] = it->second;
    }
    const auto dist = actor_->forward(obs, nullptr);
    if (settings_.greedy) return torch::tanh(dist.mean);  // robomimic's low-noise evaluation
    std::vector<torch::Tensor> eps;
    for (auto& rng : rngs_) eps.push_back(torch::randn({1, options_.action_dim}, torch_generator(rng)));
    return tanh_sample(dist, torch::cat(eps, 0)).action;
  }

  std::string name() const override { return settings_.label.empty() ? "cql" : settings_.label; }

 private:
  CqlActor actor_;
  CqlOptions options_;
  EvalSettings settings_;
  std::vector<core::Rng> rngs_;
};

}  // namespace

Cql::Cql(const CqlOptions& options, uint64_t init_seed) : options_(options), init_seed_(init_seed) {
  models::seeded_init(init_seed, [&] {
    actor_ = CqlActor(options_);
    for (int64_t i = 0; i < options_.num_critics; ++i) {
      critics_.push_back(make_critic(options_));
      targets_.push_back(make_critic(options_));
    }
    return 0;
  });
  for (size_t i = 0; i < critics_.size(); ++i) hard_copy(*targets_[i], *critics_[i]);
  log_alpha_ = torch::zeros({1}, torch::requires_grad());
  log_alpha_prime_ = torch::zeros({1}, torch::requires_grad());
  actor_optimizer_ = std::make_unique<torch::optim::Adam>(actor_->parameters(), torch::optim::AdamOptions(options_.lr_actor));
  alpha_optimizer_ = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{log_alpha_},
                                                          torch::optim::AdamOptions(options_.lr_actor));
  alpha_prime_optimizer_ = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{log_alpha_prime_},
                                                                torch::optim::AdamOptions(options_.lr_critic));
  for (auto& c : critics_)
    critic_optimizers_.push_back(
        std::make_unique<torch::optim::Adam>(c->parameters(), torch::optim::AdamOptions(options_.lr_critic)));
}

void Cql::prepare(const std::vector<Trajectory>& data) {
  check_data(data, options_.observations, options_.action_dim, /*transitions=*/true, "cql");
}

CqlDraws Cql::draw(int64_t batch, core::Rng& rng) const {
  auto gen = torch_generator(rng);
  const int64_t a = options_.action_dim, n = options_.cql_samples;
  CqlDraws d;
  d.eps_actor = torch::randn({batch, a}, gen);
  d.eps_backup = torch::randn({batch, a}, gen);
  d.rand_actions = torch::rand({batch, n, a}, gen) * 2.0 - 1.0;
  d.eps_current = torch::randn({batch, n, a}, gen);
  d.eps_next = torch::randn({batch, n, a}, gen);
  return d;
}

std::map<std::string, double> Cql::update(const std::vector<Trajectory>& data, core::Rng& rng) {
  const auto batch = sample_transitions(data, options_.batch, rng);
  const auto draws = draw(options_.batch, rng);
  return update_on(batch, draws, rng);
}

std::map<std::string, double> Cql::update_on(const TransitionBatch& batch, const CqlDraws& draws, core::Rng& rng) {
  const auto& o = options_;
  actor_->train();
  for (auto& c : critics_) c->train();
  for (auto& t : targets_) t->train();
  std::map<std::string, double> metrics;

  // 1. Actor and entropy temperature: L_pi = mean(alpha log pi(a~|s) - min_i Q_i(s, a~)),
  //    L_alpha = -mean(log alpha (log pi(a~|s) - |A|)) with the log-prob detached.
  const auto pi = tanh_sample(actor_->forward(batch.obs, &rng), draws.eps_actor);
  const double target_entropy = -static_cast<double>(o.action_dim);
  const auto alpha_loss = -(log_alpha_ * (pi.log_prob.detach() + target_entropy)).mean();
  const auto alpha = log_alpha_.exp().detach();
  torch::Tensor q_pi;
  for (auto& c : critics_) {
    const auto q = c->forward(batch.obs, pi.action, &rng).squeeze(-1);
    q_pi = q_pi.defined() ? torch::min(q_pi, q) : q;
  }
  const auto actor_loss = (alpha * pi.log_prob - q_pi).mean();
  check_finite(alpha_loss, "alpha loss", "cql");
  check_finite(actor_loss, "actor loss", "cql");
  alpha_optimizer_->zero_grad();
  alpha_loss.backward();
  alpha_optimizer_->step();
  actor_optimizer_->zero_grad();
  actor_loss.backward();
  actor_optimizer_->step();
  metrics["alpha"] = alpha.item<double>();
  metrics["alpha_loss"] = alpha_loss.item<double>();
  metrics["actor_loss"] = actor_loss.item<double>();
  metrics["log_prob"] = pi.log_prob.mean().item<double>();

  // 2. Critics, with the updated actor. Deterministic backup: y = r + (1 - done) gamma
  //    min_i Q'_i(s', a'), one a' ~ pi(s'), no entropy term.
  const int64_t n = o.cql_samples;
  const auto obs_rep = repeat_rows(batch.obs, n);
  torch::Tensor y, a_cur, lp_cur, a_next, lp_next;
  {
    torch::NoGradGuard no_grad;
    const auto next_dist = actor_->forward(batch.next_obs, &rng);
    const auto a_backup = tanh_sample(next_dist, draws.eps_backup).action;
    torch::Tensor q_next;
    for (auto& t : targets_) {
      const auto q = t->forward(batch.next_obs, a_backup, &rng).squeeze(-1);
      q_next = q_next.defined() ? torch::min(q_next, q) : q;
    }
    y = batch.rewards + (1.0 - batch.dones) * o.gamma * q_next;
    // The conservative term's policy actions, their log-probs detached (robomimic).
    const auto cur = tanh_sample(actor_->forward(batch.obs, &rng), draws.eps_current);
    const auto next = tanh_sample(next_dist, draws.eps_next);
    a_cur = cur.action;
    lp_cur = cur.log_prob;
    a_next = next.action;
    lp_next = next.log_prob;
  }
  const double rand_log_prob = o.action_dim * std::log(0.5);
  const auto alpha_prime = torch::clamp(log_alpha_prime_.exp(), 0.0, 1e6);
  std::vector<torch::Tensor> losses, gaps;
  for (size_t i = 0; i < critics_.size(); ++i) {
    auto& c = critics_[i];
    const auto q_data = c->forward(batch.obs, batch.actions, &rng).squeeze(-1);
    // [B, 3N] in robomimic's order: uniform, next-policy, current-policy; all evaluated at s.
    const auto q_cat = torch::cat({q_of_samples(c, obs_rep, draws.rand_actions, &rng) - rand_log_prob,
                                   q_of_samples(c, obs_rep, a_next, &rng) - lp_next,
                                   q_of_samples(c, obs_rep, a_cur, &rng) - lp_cur},
                                  1);
    const auto gap = o.min_q_weight * (torch::logsumexp(q_cat, 1).mean() - q_data.mean()) - o.target_q_gap;
    const auto td = torch::mse_loss(q_data, y);
    losses.push_back(td + alpha_prime.detach() * gap);
    gaps.push_back(gap);
    const auto k = std::to_string(i);
    metrics["td" + k + "_loss"] = td.item<double>();
    metrics["cql_gap" + k] = gap.item<double>();
  }
  // The Lagrange dual: minimise -mean_i C_i over log alpha' alone.
  const auto alpha_prime_loss = -(alpha_prime * torch::stack(gaps).detach()).mean();
  check_finite(alpha_prime_loss, "alpha' loss", "cql");
  for (size_t i = 0; i < losses.size(); ++i) check_finite(losses[i], "critic" + std::to_string(i) + " loss", "cql");
  alpha_prime_optimizer_->zero_grad();
  alpha_prime_loss.backward();
  alpha_prime_optimizer_->step();
  double total = metrics["actor_loss"];
  for (size_t i = 0; i < losses.size(); ++i) {
    critic_optimizers_[i]->zero_grad();
    losses[i].backward();
    critic_optimizers_[i]->step();
    soft_update(*targets_[i], *critics_[i], o.tau);
    const auto k = std::to_string(i);
    metrics["critic" + k + "_loss"] = losses[i].item<double>();
    total += metrics["critic" + k + "_loss"];
  }
  metrics["alpha_prime"] = alpha_prime.item<double>();
  metrics["alpha_prime_loss"] = alpha_prime_loss.item<double>();
  metrics["q_target"] = y.mean().item<double>();
  metrics["loss"] = total;
  return metrics;
}

void Cql::save(torch::serialize::OutputArchive& archive) const {
  write_module(archive, "actor", *actor_);
  for (size_t i = 0; i < critics_.size(); ++i) {
    write_module(archive, "critic" + std::to_string(i), *critics_[i]);
    write_module(archive, "critic_target" + std::to_string(i), *targets_[i]);
    write_optimizer(archive, "optimizer_critic" + std::to_string(i), *critic_optimizers_[i]);
  }
  archive.write("log_alpha", log_alpha_.detach());
  archive.write("log_alpha_prime", log_alpha_prime_.detach());
  write_optimizer(archive, "optimizer_actor", *actor_optimizer_);
  write_optimizer(archive, "optimizer_alpha", *alpha_optimizer_);
  write_optimizer(archive, "optimizer_alpha_prime", *alpha_prime_optimizer_);
}

void Cql::load(torch::serialize::InputArchive& archive) {
  read_module(archive, "actor", *actor_);
  for (size_t i = 0; i < critics_.size(); ++i) {
    read_module(archive, "critic" + std::to_string(i), *critics_[i]);
    read_module(archive, "critic_target" + std::to_string(i), *targets_[i]);
    read_optimizer(archive, "optimizer_critic" + std::to_string(i), *critic_optimizers_[i]);
  }
  read_tensor(archive, "log_alpha", log_alpha_);
  read_tensor(archive, "log_alpha_prime", log_alpha_prime_);
  read_optimizer(archive, "optimizer_actor", *actor_optimizer_);
  read_optimizer(archive, "optimizer_alpha", *alpha_optimizer_);
  read_optimizer(archive, "optimizer_alpha_prime", *alpha_prime_optimizer_);
}

std::unique_ptr<eval::EvalPolicy> Cql::make_eval_policy(const EvalSettings& settings) const {
  auto actor = models::seeded_init(init_seed_, [&] { return CqlActor(options_); });
  hard_copy(*actor, *actor_);
  return std::make_unique<CqlEvalPolicy>(actor, options_, settings);
}

std::unique_ptr<Algorithm> make_cql(const CqlOptions& options, uint64_t init_seed) {
  validate(options, "cql");
  return std::make_unique<Cql>(options, init_seed);
}

}  // namespace cec::baselines::robomimic
