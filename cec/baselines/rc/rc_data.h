// Training samples of the return-conditioned baselines (built as the public CEC release does): DT's
// whole trajectories with returns-to-go, AT's chains of hindsight. Pure functions of the data,
// the options and the Rng, returning plain tensors.
#pragma once
#include <torch/torch.h>

#include <string>
#include <vector>

#include "cec/baselines/rc/rc_model.h"
#include "cec/baselines/rc/rc_modes.h"
#include "cec/baselines/trajectory.h"
#include "cec/core/rng.h"

namespace cec::baselines::rc {

// Right-padded steps (zeros past each sequence's end) and the steps the loss counts.
struct RcBatch {
  RcSteps steps;
  torch::Tensor loss_mask;  // [B, T] bool: DT = steps.mask; AT = the chain's last trajectory only
};

// The undiscounted return sum_t r_t, summed in double (the one value every comparison uses).
double trajectory_return(const Trajectory& traj);

// DT: R_t = sum_{k >= t} r_k for rewards [T] float32; returns [T] float32.
torch::Tensor returns_to_go(const torch::Tensor& rewards_t);

// DT sample b is trajectory indices[b] as a whole: R_t returns-to-go, timesteps 0 .. T-1, actions
// as recorded; loss_mask = mask. obs_key: the model's state key. A trajectory without that key,
// with no steps or with badly typed actions / rewards is a cec::InputError naming its source.
RcBatch dt_batch(const std::vector<Trajectory>& data, const std::vector<int64_t>& indices, const std::string& obs_key);
// batch_size trajectories drawn uniformly (with replacement) from data.
RcBatch sample_dt_batch(const std::vector<Trajectory>& data, int64_t batch_size, const std::string& obs_key,
                        core::Rng& rng);

struct ChainOptions {
  // n ~ U{episodes_min .. episodes_max} trajectories per chain (AT: 1..4; Irreversible Path 1..3).
  int64_t episodes_min = 1;
  int64_t episodes_max = 4;
  // chain (the release): timesteps count over the whole chain; episode: they restart at 0 in
  // each trajectory, as at evaluation.
  ChainTimesteps timesteps = ChainTimesteps::kChain;

  template <class V>
  void fields(V& v) {
    v("episodes_min", episodes_min);
    v("episodes_max", episodes_max);
    v("timesteps", timesteps);
  }
};
void validate(const ChainOptions& o, const std::string& where);

// The trajectories of one curriculum level: indices [begin, end) of the data.
struct LevelRange {
  int64_t level = 0, begin = 0, end = 0;
  int64_t size() const { return end - begin; }
};
// The data's levels in order of appearance. A level whose trajectories are not contiguous is a
// cec::InputError (chains take consecutive trajectories of one level).
std::vector<LevelRange> level_ranges(const std::vector<Trajectory>& data);

// One chain's trajectories, in data order: n ~ U{episodes_min .. episodes_max}, a level uniform
// among the levels, n clamped to that level's size, start uniform in the level and redrawn
// uniformly among the starts that fit when start + n would overflow the level's end.
std::vector<int64_t> sample_chain(const std::vector<LevelRange>& levels, const ChainOptions& o, core::Rng& rng);

// Chain b is the trajectories chains[b], sorted ascending by return (stable for ties) and
// concatenated: R* = the largest return; R_t = R* - sum_{k<t} r_k, restarting in each trajectory;
// d_t = 0 except at each trajectory's last step, d = 1[G >= R*]; timesteps per o.timesteps; the
// loss mask covers the last (best) trajectory only. Same input errors as dt_batch.
RcBatch at_batch(const std::vector<Trajectory>& data, const std::vector<std::vector<int64_t>>& chains,
                 const std::string& obs_key, const ChainOptions& o);
// batch_size chains from sample_chain over level_ranges(data).
RcBatch sample_at_batch(const std::vector<Trajectory>& data, int64_t batch_size, const std::string& obs_key,
                        const ChainOptions& o, core::Rng& rng);

}  // namespace cec::baselines::rc
