// A PPO source agent as a policy that acts: its architecture, the policy file format
// (docs/ppo.md) and act(obs, recurrent state). The evaluator loads the RL oracles through this.
#pragma once
#include <torch/torch.h>

#include <string>
#include <vector>

#include "cec/core/rng.h"
#include "cec/rl/actor_critic.h"
#include "models/impala_cnn.h"
#include "models/symbolic_encoder.h"

namespace cec::rl {

// Everything needed to rebuild the network: written into every policy file.
struct PolicyArch {
  std::string field = "symbolic";        // observation field read: "rgb" or "symbolic"
  std::vector<int64_t> obs_shape;        // [C, H, W], uint8
  int64_t num_actions = 0;
  int64_t hidden = 256;
  models::ImpalaCnnOptions impala;       // used when field == "rgb"
  models::SymbolicEncoderOptions symbolic;  // used when field == "symbolic"
  // Provenance, for reports: task and difficulty the agent last trained at, frames seen.
  std::string task;
  double difficulty = 0;
  int64_t frames = 0;
};

ActorCritic build_actor_critic(const PolicyArch& arch);

struct PolicyAct {
  torch::Tensor actions_n;  // [N] int64
  torch::Tensor h_nh;       // [N, H] state to pass to the next call
  torch::Tensor logits_na;  // [N, A]
  torch::Tensor value_n;    // [N]
};

class PpoPolicy {
 public:
  PpoPolicy(PolicyArch arch, ActorCritic net);
  // Reads a policy file written by save() (or by `cec collect ppo`); errors name the file.
  static PpoPolicy load(const std::string& path, torch::Device device = torch::kCPU);
  // Atomic write (temporary file + rename).
  void save(const std::string& path) const;

  torch::Tensor initial_state(int64_t n) const { return net_->initial_state(n); }
  // obs_n [N, C, H, W] uint8 of arch().field; h_nh [N, H]; first_n [N] bool, true at the first
  // step of an episode (the state is reset there). greedy: argmax (the paper's evaluation);
  // otherwise sampled with `rng` (required then). Runs without gradients.
  PolicyAct act(const torch::Tensor& obs_n, const torch::Tensor& h_nh, const torch::Tensor& first_n,
                bool greedy, core::Rng* rng = nullptr) const;

  const PolicyArch& arch() const { return arch_; }
  PolicyArch& arch() { return arch_; }
  ActorCritic& net() { return net_; }
  const ActorCritic& net() const { return net_; }

 private:
  PolicyArch arch_;
  ActorCritic net_;
};

// Draws one action per row of logits_na from the categorical distribution with `rng`
// (inverse-CDF, so the draw is a function of the RNG state alone).
torch::Tensor sample_actions(const torch::Tensor& logits_na, core::Rng& rng);

// Serialisation of the architecture into / out of an archive (shared with the run checkpoint).
void write_arch(torch::serialize::OutputArchive& ar, const PolicyArch& arch);
PolicyArch read_arch(torch::serialize::InputArchive& ar, const std::string& where);

}  // namespace cec::rl
