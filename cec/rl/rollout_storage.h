// One PPO rollout of T steps for N envs, kept as [T, N, ...] tensors, plus the recurrent state at
// the start of every BPTT chunk so that minibatches of whole chunks can be replayed through time.
#pragma once
#include <torch/torch.h>

#include <vector>

namespace cec::rl {

struct ChunkBatch {
  torch::Tensor obs_tn;      // [L, B, ...] observations of B chunks of L steps
  torch::Tensor first_tn;    // [L, B] bool
  torch::Tensor h0_nh;       // [B, H] state carried into each chunk (as recorded while acting)
  torch::Tensor actions_tn, old_logp_tn, old_values_tn, advantages_tn, returns_tn;  // [L, B]
};

class RolloutStorage {
 public:
  // obs_shape: one observation's shape; obs_dtype its dtype. T must be a multiple of chunk_len.
  RolloutStorage(int64_t T, int64_t N, std::vector<int64_t> obs_shape, torch::Dtype obs_dtype,
                 int64_t hidden, int64_t chunk_len);

  int64_t steps() const { return T_; }
  int64_t envs() const { return N_; }
  int64_t chunk_len() const { return L_; }
  int64_t num_chunks() const { return (T_ / L_) * N_; }

  // Records step t: the observation acted on, its `first` flag and the state before the step
  // (stored when t starts a chunk), and what acting produced.
  void insert(int64_t t, const torch::Tensor& obs_n, const torch::Tensor& first_n, const torch::Tensor& h_nh,
              const torch::Tensor& actions_n, const torch::Tensor& logp_n, const torch::Tensor& values_n,
              const torch::Tensor& rewards_n, const torch::Tensor& dones_n);
  // Fills advantages and returns by GAE, bootstrapped with the value of the next observation.
  void compute_returns(const torch::Tensor& last_values_n, double gamma, double lambda);
  // The chunks with flat indices `ids` (chunk id = k * N + n for chunk k of env n).
  ChunkBatch gather(const std::vector<int64_t>& ids) const;

  const torch::Tensor& rewards_tn() const { return rewards_; }
  const torch::Tensor& dones_tn() const { return dones_; }
  const torch::Tensor& advantages_tn() const { return advantages_; }
  const torch::Tensor& returns_tn() const { return returns_; }
  const torch::Tensor& values_tn() const { return values_; }

 private:
  int64_t T_, N_, L_;
  torch::Tensor obs_, first_, h_chunk_knh_, actions_, logp_, values_, rewards_, dones_, advantages_, returns_;
};

}  // namespace cec::rl
