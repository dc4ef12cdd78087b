// DT samples and AT chains: each sequence is built per step as [T] tensors, then the batch is
// right-padded with zeros to its longest sequence.
#include "cec/baselines/rc/rc_data.h"

#include <algorithm>
#include <numeric>
#include <set>

#include "cec/core/error.h"

namespace cec::baselines::rc {

namespace {
const char* kRcDataWhere = "rc data";

// One training sequence before padding: its trajectories in order, and the per-step tokens the
// sampler computed for the concatenation.
struct Sequence {
  std::vector<const Trajectory*> parts;
  torch::Tensor returns_t, dones_t, timesteps_t, loss_mask_t;
};

void check_trajectory(const Trajectory& traj, const std::string& obs_key) {
  const std::string where = std::string(kRcDataWhere) + " (" + traj.source + ")";
  if (!traj.actions.defined() || traj.actions.dim() != 1 || traj.actions.scalar_type() != torch::kLong)
    fail_input(where, "actions", "[T] int64 (discrete actions)",
               traj.actions.defined() ? c10::str(traj.actions.sizes()) + " " + c10::toString(traj.actions.scalar_type())
                                      : "undefined");
  const int64_t T = traj.length();
  if (T < 1) fail_input(where, "actions", "at least one step", "0 steps");
  if (!traj.rewards.defined() || traj.rewards.sizes() != torch::IntArrayRef({T}) ||
      traj.rewards.scalar_type() != torch::kFloat)
    fail_input(where, "rewards", "[" + std::to_string(T) + "] float32",
               traj.rewards.defined() ? c10::str(traj.rewards.sizes()) + " " + c10::toString(traj.rewards.scalar_type())
                                      : "undefined");
  const auto it = traj.obs.find(obs_key);
  if (it == traj.obs.end()) fail_input(where, "obs['" + obs_key + "']", "the model's state key", "no such key");
  const auto& x = it->second;
  if (!x.defined() || x.dim() < 2 || x.size(0) != T || x.scalar_type() != torch::kByte)
    fail_input(where, "obs['" + obs_key + "']", "[" + std::to_string(T) + ", ...] uint8",
               x.defined() ? c10::str(x.sizes()) + " " + c10::toString(x.scalar_type()) : "undefined");
}

RcBatch collate(const std::vector<Sequence>& seqs, const std::string& obs_key) {
  const int64_t B = static_cast<int64_t>(seqs.size());
  check(B >= 1, "rc data: a batch needs at least one sequence");
  int64_t T = 0;
  for (const auto& s : seqs) T = std::max(T, s.returns_t.size(0));
  const auto step_shape = seqs.front().parts.front()->obs.at(obs_key).sizes().slice(1).vec();
  std::vector<int64_t> obs_shape{B, T};
  obs_shape.insert(obs_shape.end(), step_shape.begin(), step_shape.end());

  RcBatch out;
  auto& st = out.steps;
  st.obs[obs_key] = torch::zeros(obs_shape, torch::kByte);
  st.returns = torch::zeros({B, T}, torch::kFloat);
  st.actions = torch::zeros({B, T}, torch::kLong);
  st.rewards = torch::zeros({B, T}, torch::kFloat);
  st.dones = torch::zeros({B, T}, torch::kLong);
  st.timesteps = torch::zeros({B, T}, torch::kLong);
  st.mask = torch::zeros({B, T}, torch::kBool);
  out.loss_mask = torch::zeros({B, T}, torch::kBool);
  for (int64_t b = 0; b < B; ++b) {
    const auto& s = seqs[static_cast<size_t>(b)];
    std::vector<torch::Tensor> obs, actions, rewards;
    for (const auto* p : s.parts) {
      const auto& x = p->obs.at(obs_key);
      if (x.sizes().slice(1) != torch::IntArrayRef(step_shape))
        fail_input(std::string(kRcDataWhere) + " (" + p->source + ")", "obs['" + obs_key + "']",
                   "per-step shape " + c10::str(torch::IntArrayRef(step_shape)) + " as the batch's first trajectory",
                   c10::str(x.sizes().slice(1)));
      obs.push_back(x);
      actions.push_back(p->actions);
      rewards.push_back(p->rewards);
    }
    const int64_t n = s.returns_t.size(0);
    st.obs[obs_key][b].slice(0, 0, n).copy_(torch::cat(obs, 0));
    st.actions[b].slice(0, 0, n).copy_(torch::cat(actions, 0));
    st.rewards[b].slice(0, 0, n).copy_(torch::cat(rewards, 0));
    st.returns[b].slice(0, 0, n).copy_(s.returns_t);
    st.dones[b].slice(0, 0, n).copy_(s.dones_t);
    st.timesteps[b].slice(0, 0, n).copy_(s.timesteps_t);
    st.mask[b].slice(0, 0, n).fill_(true);
    out.loss_mask[b].slice(0, 0, n).copy_(s.loss_mask_t);
  }
  return out;
}

const Trajectory& at_index(const std::vector<Trajectory>& data, int64_t i) {
  check(i >= 0 && i < static_cast<int64_t>(data.size()), "rc data: trajectory index out of range");
  return data[static_cast<size_t>(i)];
}
}  // namespace

double trajectory_return(const Trajectory& traj) {
  return traj.rewards.defined() ? traj.rewards.to(torch::kDouble).sum().item<double>() : 0.0;
}

torch::Tensor returns_to_go(const torch::Tensor& rewards_t) {
  const auto r = rewards_t.to(torch::kDouble);
  return r.flip({0}).cumsum(0).flip({0}).to(torch::kFloat);
}

RcBatch dt_batch(const std::vector<Trajectory>& data, const std::vector<int64_t>& indices, const std::string& obs_key) {
  std::vector<Sequence> seqs;
  for (auto i : indices) {
    const auto& traj = at_index(data, i);
    check_trajectory(traj, obs_key);
    const int64_t T = traj.length();
    Sequence s;
    s.parts = {&traj};
    s.returns_t = returns_to_go(traj.rewards);
    s.dones_t = torch::zeros({T}, torch::kLong);
    s.timesteps_t = torch::arange(T, torch::kLong);
    s.loss_mask_t = torch::ones({T}, torch::kBool);
    seqs.push_back(std::move(s));
  }
  return collate(seqs, obs_key);
}

RcBatch sample_dt_batch(const std::vector<Trajectory>& data, int64_t batch_size, const std::string& obs_key,
                        core::Rng& rng) {
  if (data.empty()) fail_input(kRcDataWhere, "data", "at least one trajectory", "none");
  check(batch_size >= 1, "sample_dt_batch: batch_size must be >= 1");
  std::vector<int64_t> indices;
  for (int64_t b = 0; b < batch_size; ++b) indices.push_back(rng.uniform_int(0, static_cast<int64_t>(data.size()) - 1));
  return dt_batch(data, indices, obs_key);
}

void validate(const ChainOptions& o, const std::string& where) {
  if (o.episodes_min < 1) fail_input(where, "episodes_min", "an integer >= 1", std::to_string(o.episodes_min));
  if (o.episodes_max < o.episodes_min)
    fail_input(where, "episodes_max", "an integer >= episodes_min (" + std::to_string(o.episodes_min) + ")",
               std::to_string(o.episodes_max));
}

std::vector<LevelRange> level_ranges(const std::vector<Trajectory>& data) {
  std::vector<LevelRange> out;
  std::set<int64_t> seen;
  for (size_t i = 0; i < data.size(); ++i) {
    const int64_t level = data[i].level;
    if (!out.empty() && out.back().level == level) {
      out.back().end = static_cast<int64_t>(i) + 1;
      continue;
    }
    if (seen.count(level))
      fail_input(std::string(kRcDataWhere) + " (" + data[i].source + ")", "level",
                 "the trajectories of level " + std::to_string(level) + " contiguous in the data",
                 "level " + std::to_string(level) + " again at trajectory " + std::to_string(i) + " after level " +
                     std::to_string(out.back().level));
    seen.insert(level);
    out.push_back({level, static_cast<int64_t>(i), static_cast<int64_t>(i) + 1});
  }
  return out;
}

std::vector<int64_t> sample_chain(const std::vector<LevelRange>& levels, const ChainOptions& o, core::Rng& rng) {
  if (levels.empty()) fail_input(kRcDataWhere, "data", "at least one trajectory", "none");
  int64_t n = rng.uniform_int(o.episodes_min, o.episodes_max);
  const auto& lv = levels[static_cast<size_t>(rng.uniform_int(0, static_cast<int64_t>(levels.size()) - 1))];
  n = std::min(n, lv.size());
  int64_t start = rng.uniform_int(0, lv.size() - 1);
  if (start + n > lv.size()) start = rng.uniform_int(0, lv.size() - n);
  std::vector<int64_t> chain(static_cast<size_t>(n));
  std::iota(chain.begin(), chain.end(), lv.begin + start);
  return chain;
}

RcBatch at_batch(const std::vector<Trajectory>& data, const std::vector<std::vector<int64_t>>& chains,
                 const std::string& obs_key, const ChainOptions& o) {
  std::vector<Sequence> seqs;
  for (const auto& chain : chains) {
    check(!chain.empty(), "at_batch: an empty chain");
    std::vector<const Trajectory*> parts;
    std::vector<double> returns;
    for (auto i : chain) {
      const auto& traj = at_index(data, i);
      check_trajectory(traj, obs_key);
      parts.push_back(&traj);
      returns.push_back(trajectory_return(traj));
    }
    std::vector<size_t> order(parts.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return returns[a] < returns[b]; });
    const double best = returns[order.back()];

    Sequence s;
    std::vector<torch::Tensor> rtg, dones, timesteps, loss_mask;
    int64_t offset = 0;
    for (size_t k = 0; k < order.size(); ++k) {
      const Trajectory& traj = *parts[order[k]];
      const int64_t T = traj.length();
      s.parts.push_back(&traj);
      const auto r = traj.rewards.to(torch::kDouble);
      rtg.push_back((best - (r.cumsum(0) - r)).to(torch::kFloat));
      auto d = torch::zeros({T}, torch::kLong);
      d[T - 1] = returns[order[k]] >= best ? 1 : 0;
      dones.push_back(d);
      timesteps.push_back(torch::arange(T, torch::kLong) + (o.timesteps == ChainTimesteps::kChain ? offset : 0));
      loss_mask.push_back(torch::full({T}, k + 1 == order.size(), torch::kBool));
      offset += T;
    }
    s.returns_t = torch::cat(rtg);
    s.dones_t = torch::cat(dones);
    s.timesteps_t = torch::cat(timesteps);
    s.loss_mask_t = torch::cat(loss_mask);
    seqs.push_back(std::move(s));
  }
  return collate(seqs, obs_key);
}

RcBatch sample_at_batch(const std::vector<Trajectory>& data, int64_t batch_size, const std::string& obs_key,
                        const ChainOptions& o, core::Rng& rng) {
  check(batch_size >= 1, "sample_at_batch: batch_size must be >= 1");
  const auto levels = level_ranges(data);
  std::vector<std::vector<int64_t>> chains;
  for (int64_t b = 0; b < batch_size; ++b) chains.push_back(sample_chain(levels, o, rng));
  return at_batch(data, chains, obs_key, o);
}

}  // namespace cec::baselines::rc
