// BC-RNN (robomimic's RNN_GMM, algo/bc.py): observation encoder -> 2-layer LSTM -> linear
// heads of a 5-mode Gaussian mixture (tanh means, softplus + 1e-4 scales), trained by maximum
// likelihood on 10-step windows from a zero LSTM state; evaluated with the LSTM state reset at
// every episode start and every 10 env steps, sampling the low-noise mixture.
#pragma once
#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "cec/baselines/algorithm.h"
#include "cec/baselines/robomimic/obs_encoder.h"
#include "models/gmm_head.h"

namespace cec::baselines::robomimic {

// The method's name: `method:` in configs, its config section, its runs' and exports' method.
inline constexpr const char* kBcRnnMethod = "bc_rnn";

struct BcRnnOptions {
  std::vector<core::ObsSpec> observations = lift_low_dim_observations();
  models::ResNetSpatialSoftmaxOptions camera;  // for 3-D keys (image setting)
  int64_t action_dim = 7;
  int64_t rnn_hidden = 400;  // paper low-dim (image: 1000); CPU configs use 128
  int64_t rnn_layers = 2;
  // Training window length and the evaluation's state-reset horizon (robomimic's
  // train.seq_length = algo.rnn.horizon = 10).
  int64_t seq_len = 10;
  int64_t gmm_modes = 5;
  double min_scale = 1e-4;   // softplus(scale) + min_scale
  double eval_scale = 1e-4;  // low_noise_eval: every scale set to this before sampling (0: the mode's mean)
  double lr = 1e-4;          // Adam, no decay, no L2, no gradient clipping
  int64_t batch = 100;       // windows per update, low-dim (image: 16)

  template <class V>
  void fields(V& v) {
    v("observations", observations);
    v("camera", camera);
    v("action_dim", action_dim);
    v("rnn_hidden", rnn_hidden);
    v("rnn_layers", rnn_layers);
    v("seq_len", seq_len);
    v("gmm_modes", gmm_modes);
    v("min_scale", min_scale);
    v("eval_scale", eval_scale);
    v("lr", lr);
    v("batch", batch);
  }
  RoboObsEncoderOptions encoder() const { return {observations, camera}; }
};

// cec::InputError naming `where` and the key for any value out of range.
void validate(const BcRnnOptions& options, const std::string& where);

// The LSTM's (h, c), each [layers, B, hidden]; undefined means zeros (a sequence start).
struct LstmState {
  torch::Tensor h, c;
};

class BcRnnNetImpl : public torch::nn::Module {
 public:
  explicit BcRnnNetImpl(const BcRnnOptions& options);

  // obs_bt key -> [B, T, ...] -> mixture parameters [B, T, ...] and the state after step T.
  std::pair<models::HeadParams, LstmState> forward(const ObsMap& obs_bt, const LstmState& state, core::Rng* rng);
  models::GmmHead head() const { return head_; }
  const BcRnnOptions& options() const { return options_; }

 private:
  BcRnnOptions options_;
  RoboObsEncoder encoder_{nullptr};
  torch::nn::LSTM lstm_{nullptr};
  models::GmmHead head_{nullptr};
};
TORCH_MODULE(BcRnnNet);

class BcRnn : public Algorithm {
 public:
  // Builds the network inside models::seeded_init(init_seed, ...); options must be valid.
  BcRnn(const BcRnnOptions& options, uint64_t init_seed);

  std::string method() const override { return kBcRnnMethod; }
  void prepare(const std::vector<Trajectory>& data) override;
  // Metrics: loss (= -mean log-likelihood of the window's actions).
  std::map<std::string, double> update(const std::vector<Trajectory>& data, core::Rng& rng) override;
  void save(torch::serialize::OutputArchive& archive) const override;  // "net", "optimizer"
  void load(torch::serialize::InputArchive& archive) override;
  // A snapshot of the current network: later updates do not change it.
  std::unique_ptr<eval::EvalPolicy> make_eval_policy(const EvalSettings& settings) const override;
  int64_t samples_per_update(const std::vector<Trajectory>& data) const override;

  // -mean_{b,t} log pi(a_bt | o_b,1..t) from a zero state, in the network's current mode.
  torch::Tensor loss(const WindowBatch& batch, core::Rng* rng);
  BcRnnNet net() const { return net_; }
  const BcRnnOptions& options() const { return options_; }

 private:
  BcRnnOptions options_;
  uint64_t init_seed_;
  BcRnnNet net_{nullptr};
  std::unique_ptr<torch::optim::Adam> optimizer_;
};

// validate(options, "bc_rnn"), then the algorithm.
std::unique_ptr<Algorithm> make_bc_rnn(const BcRnnOptions& options, uint64_t init_seed);

}  // namespace cec::baselines::robomimic
