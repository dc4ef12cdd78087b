// Rollout storage: fixed tensors written step by step, advantages by GAE, chunk gathering for
// recurrent minibatches.
#include "cec/rl/rollout_storage.h"

#include "cec/core/error.h"
#include "cec/rl/gae.h"

namespace cec::rl {

RolloutStorage::RolloutStorage(int64_t T, int64_t N, std::vector<int64_t> obs_shape, torch::Dtype obs_dtype,
                               int64_t hidden, int64_t chunk_len)
    : T_(T), N_(N), L_(chunk_len) {
  check(T > 0 && N > 0 && chunk_len > 0 && T % chunk_len == 0,
        "RolloutStorage: rollout length must be a positive multiple of the chunk length");
  std::vector<int64_t> shape{T, N};
  shape.insert(shape.end(), obs_shape.begin(), obs_shape.end());
  obs_ = torch::zeros(shape, obs_dtype);
  first_ = torch::zeros({T, N}, torch::kBool);
  h_chunk_knh_ = torch::zeros({T / L_, N, hidden});
  actions_ = torch::zeros({T, N}, torch::kInt64);
  logp_ = torch::zeros({T, N});
  values_ = torch::zeros({T, N});
  rewards_ = torch::zeros({T, N});
  dones_ = torch::zeros({T, N});
  advantages_ = torch::zeros({T, N});
  returns_ = torch::zeros({T, N});
}

void RolloutStorage::insert(int64_t t, const torch::Tensor& obs_n, const torch::Tensor& first_n,
                            const torch::Tensor& h_nh, const torch::Tensor& actions_n,
                            const torch::Tensor& logp_n, const torch::Tensor& values_n,
                            const torch::Tensor& rewards_n, const torch::Tensor& dones_n) {
  check(t >= 0 && t < T_, "RolloutStorage::insert: step out of range");
  obs_[t].copy_(obs_n);
  first_[t].copy_(first_n);
  if (t % L_ == 0) h_chunk_knh_[t / L_].copy_(h_nh);
  actions_[t].copy_(actions_n);
  logp_[t].copy_(logp_n);
  values_[t].copy_(values_n);
  rewards_[t].copy_(rewards_n);
  dones_[t].copy_(dones_n);
}

void RolloutStorage::compute_returns(const torch::Tensor& last_values_n, double gamma, double lambda) {
  auto g = compute_gae(rewards_, values_, dones_, last_values_n, gamma, lambda);
  advantages_ = g.advantages_tn;
  returns_ = g.returns_tn;
}

ChunkBatch RolloutStorage::gather(const std::vector<int64_t>& ids) const {
  const int64_t B = static_cast<int64_t>(ids.size());
  std::vector<int64_t> time_idx(L_ * B), env_idx(L_ * B), k_idx(B), n_idx(B);
  for (int64_t b = 0; b < B; ++b) {
    check(ids[b] >= 0 && ids[b] < num_chunks(), "RolloutStorage::gather: chunk id out of range");
    const int64_t k = ids[b] / N_, n = ids[b] % N_;
    k_idx[b] = k;
    n_idx[b] = n;
    for (int64_t l = 0; l < L_; ++l) {
      time_idx[l * B + b] = k * L_ + l;
      env_idx[l * B + b] = n;
    }
  }
  const auto ti = torch::tensor(time_idx), ei = torch::tensor(env_idx);
  auto pick = [&](const torch::Tensor& x) {
    auto flat = x.index({ti, ei});
    std::vector<int64_t> shape{L_, B};
    for (int64_t d = 2; d < x.dim(); ++d) shape.push_back(x.size(d));
    return flat.view(shape);
  };
  ChunkBatch out;
  out.obs_tn = pick(obs_);
  out.first_tn = pick(first_);
  out.h0_nh = h_chunk_knh_.index({torch::tensor(k_idx), torch::tensor(n_idx)});
  out.actions_tn = pick(actions_);
  out.old_logp_tn = pick(logp_);
  out.old_values_tn = pick(values_);
  out.advantages_tn = pick(advantages_);
  out.returns_tn = pick(returns_);
  return out;
}

}  // namespace cec::rl
