// BC-RNN: network, maximum-likelihood update on sampled windows, and its evaluation policy.
#include "cec/baselines/robomimic/bc_rnn.h"

#include <tuple>

#include "cec/baselines/robomimic/sampling.h"
#include "cec/core/error.h"
#include "models/seeded_init.h"

namespace cec::baselines::robomimic {

void validate(const BcRnnOptions& o, const std::string& where) {
  validate(o.encoder(), where);
  require_int(where, "action_dim", o.action_dim, 1);
  require_int(where, "rnn_hidden", o.rnn_hidden, 1);
  require_int(where, "rnn_layers", o.rnn_layers, 1);
  require_int(where, "seq_len", o.seq_len, 1);
  require_int(where, "gmm_modes", o.gmm_modes, 1);
  require_real(where, "min_scale", o.min_scale, 0.0, 1e3, true);
  require_real(where, "eval_scale", o.eval_scale, 0.0, 1e3, false);
  require_real(where, "lr", o.lr, 0.0, 1.0, true);
  require_int(where, "batch", o.batch, 1);
}

BcRnnNetImpl::BcRnnNetImpl(const BcRnnOptions& options) : options_(options) {
  encoder_ = register_module("encoder", RoboObsEncoder(options_.encoder()));
  lstm_ = register_module(
      "lstm", torch::nn::LSTM(torch::nn::LSTMOptions(encoder_->out_dim(), options_.rnn_hidden)
                                  .num_layers(options_.rnn_layers)
                                  .batch_first(true)));
  // actor_layer_dims = (): each of the three heads is one linear layer on the LSTM output, with a
  // unit-gain initialisation (robomimic does not shrink the means' layer).
  head_ = register_module("head", models::GmmHead(options_.rnn_hidden, models::GmmHeadOptions()
                                                                           .action_dim(options_.action_dim)
                                                                           .modes(options_.gmm_modes)
                                                                           .hidden(options_.rnn_hidden)
                                                                           .layers(1)
                                                                           .min_scale(options_.min_scale)
                                                                           .eval_scale(options_.eval_scale)
                                                                           .mean_last_layer_gain(1.0)));
}

std::pair<models::HeadParams, LstmState> BcRnnNetImpl::forward(const ObsMap& obs_bt, const LstmState& state,
                                                               core::Rng* rng) {
  const auto x_btf = encoder_->forward(obs_bt, rng);
  check(x_btf.dim() == 3, "BcRnnNet: observations must be [B, T, ...]");
  auto out = state.h.defined() ? lstm_->forward(x_btf, std::make_tuple(state.h, state.c)) : lstm_->forward(x_btf);
  const auto& [y_bth, hc] = out;
  return {head_->forward(y_bth), LstmState{std::get<0>(hc), std::get<1>(hc)}};
}

namespace {

// The parameters of time step 0 of [B, 1, ...] parameters: [B, ...].
models::HeadParams first_step(const models::HeadParams& p) {
  return {torch::Tensor(), p.means_nka.select(1, 0), p.scales_nka.select(1, 0), p.mix_logits_nk.select(1, 0)};
}

class BcRnnEvalPolicy : public eval::EvalPolicy {
 public:
  BcRnnEvalPolicy(BcRnnNet net, EvalSettings settings) : net_(std::move(net)), settings_(std::move(settings)) {
    net_->eval();
  }

  void begin(int64_t runs, int64_t first_run) override {
    const auto& o = net_->options();
    state_ = {torch::zeros({o.rnn_layers, runs, o.rnn_hidden}), torch::zeros({o.rnn_layers, runs, o.rnn_hidden})};
    counter_.assign(static_cast<size_t>(runs), 0);
    rngs_ = eval::run_rngs(settings_.seed, runs, first_run);
  }

  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& episode_start_r) override {
    torch::NoGradGuard no_grad;
    const int64_t runs = static_cast<int64_t>(rngs_.size());
    if (!episode_start_r.defined() || episode_start_r.dim() != 1 || episode_start_r.size(0) != runs)
      fail_input(name(), "episode_start", "[" + std::to_string(runs) + "] bool",
                 episode_start_r.defined() ? c10::str(episode_start_r.sizes()) : "undefined");
    const auto start_r = episode_start_r.to(torch::kBool).contiguous();
    // robomimic resets the state at every episode start and whenever counter % horizon == 0,
    // as each training window starts from a zero state.
    std::vector<int64_t> reset;
    for (int64_t r = 0; r < runs; ++r) {
      if (start_r[r].item<bool>()) counter_[r] = 0;
      if (counter_[r] % net_->options().seq_len == 0) reset.push_back(r);
      ++counter_[r];
    }
    if (!reset.empty()) {
      const auto rows = torch::tensor(reset, torch::kInt64);
      state_.h.index_fill_(1, rows, 0.0);
      state_.c.index_fill_(1, rows, 0.0);
    }
    ObsMap obs_bt;
    for (const auto& k : net_->options().observations) {
      const auto it = obs_r.find(k.key);
      if (it != obs_r.end()) obs_bt[k.key] = it->second.unsqueeze(1);
    }
    auto [params, state] = net_->forward(obs_bt, state_, nullptr);
    state_ = state;
    const auto p = first_step(params);
    std::vector<torch::Tensor> actions;
    for (int64_t r = 0; r < runs; ++r)
      actions.push_back(settings_.greedy && settings_.gmm_mode ? net_->head()->mode_mean(p.rows(r))
                                                               : net_->head()->act(p.rows(r), settings_.greedy, rngs_[r]));
    return torch::cat(actions, 0).to(torch::kFloat32);
  }

  std::string name() const override { return settings_.label.empty() ? "bc_rnn" : settings_.label; }

 private:
  BcRnnNet net_;
  EvalSettings settings_;
  LstmState state_;
  std::vector<int64_t> counter_;  // env steps of the current episode, per run
  std::vector<core::Rng> rngs_;
};

}  // namespace

BcRnn::BcRnn(const BcRnnOptions& options, uint64_t init_seed) : options_(options), init_seed_(init_seed) {
  net_ = models::seeded_init(init_seed, [&] { return BcRnnNet(options_); });
  optimizer_ = std::make_unique<torch::optim::Adam>(net_->parameters(), torch::optim::AdamOptions(options_.lr));
}

void BcRnn::prepare(const std::vector<Trajectory>& data) {
  check_data(data, options_.observations, options_.action_dim, /*transitions=*/false, "bc_rnn");
}

torch::Tensor BcRnn::loss(const WindowBatch& batch, core::Rng* rng) {
  const auto [params, state] = net_->forward(batch.obs, LstmState{}, rng);
  return -net_->head()->log_prob(params, batch.actions).mean();
}

std::map<std::string, double> BcRnn::update(const std::vector<Trajectory>& data, core::Rng& rng) {
  net_->train();
  const auto batch = sample_windows(data, options_.batch, options_.seq_len, rng);
  const auto l = loss(batch, &rng);
  check_finite(l, "loss", "bc_rnn");
  optimizer_->zero_grad();
  l.backward();
  optimizer_->step();
  return {{"loss", l.item<double>()}};
}

void BcRnn::save(torch::serialize::OutputArchive& archive) const {
  write_module(archive, "net", *net_);
  write_optimizer(archive, "optimizer", *optimizer_);
}

void BcRnn::load(torch::serialize::InputArchive& archive) {
  read_module(archive, "net", *net_);
  read_optimizer(archive, "optimizer", *optimizer_);
}

std::unique_ptr<eval::EvalPolicy> BcRnn::make_eval_policy(const EvalSettings& settings) const {
  auto copy = models::seeded_init(init_seed_, [&] { return BcRnnNet(options_); });
  hard_copy(*copy, *net_);
  return std::make_unique<BcRnnEvalPolicy>(copy, settings);
}

int64_t BcRnn::samples_per_update(const std::vector<Trajectory>&) const { return options_.batch * options_.seq_len; }

std::unique_ptr<Algorithm> make_bc_rnn(const BcRnnOptions& options, uint64_t init_seed) {
  validate(options, "bc_rnn");
  return std::make_unique<BcRnn>(options, init_seed);
}

}  // namespace cec::baselines::robomimic
