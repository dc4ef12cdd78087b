// Window and transition sampling over in-memory demonstrations.
#include "cec/baselines/robomimic/sampling.h"

#include <algorithm>

#include "cec/core/error.h"

namespace cec::baselines::robomimic {

namespace {

std::string name_of(const Trajectory& t, size_t i) {
  return t.source.empty() ? "trajectory " + std::to_string(i) : t.source;
}

// Cumulative step counts: starts[i] is the flat index of demo i's first step; back() the total.
std::vector<int64_t> cumulative_lengths(const std::vector<Trajectory>& data, const std::string& where) {
  if (data.empty()) fail_input(where, "data", "at least one trajectory", "none");
  std::vector<int64_t> starts{0};
  for (size_t i = 0; i < data.size(); ++i) {
    const auto& a = data[i].actions;
    if (!a.defined() || a.dim() != 2)
      fail_input(where, name_of(data[i], i) + ": actions", "[T, A] float32",
                 a.defined() ? c10::str(a.sizes()) : "undefined");
    starts.push_back(starts.back() + data[i].length());
  }
  if (starts.back() == 0) fail_input(where, "data", "at least one step", "only empty trajectories");
  return starts;
}

// (demo, step) of a flat step index.
std::pair<size_t, int64_t> locate(const std::vector<int64_t>& starts, int64_t flat) {
  const auto it = std::upper_bound(starts.begin(), starts.end(), flat);
  const size_t demo = static_cast<size_t>(it - starts.begin()) - 1;
  return {demo, flat - starts[demo]};
}

const torch::Tensor& key_of(const ObsMap& obs, const std::string& key, const Trajectory& t, size_t i,
                            const std::string& field, const std::string& where) {
  const auto it = obs.find(key);
  if (it == obs.end() || !it->second.defined())
    fail_input(where, name_of(t, i) + ": " + field + "['" + key + "']", "a [T, ...] tensor", "no such key");
  return it->second;
}

// The samples' steps: sample b reads steps idx[b] ([k] int64) of demo demo[b].
struct Picks {
  std::vector<size_t> demo;
  std::vector<torch::Tensor> idx;
};

// field(trajectory) [T, ...] -> [B, k, ...] in sample order. One index_select per demo rather
// than per sample: a batch touches far fewer demos than it has rows.
template <class Field>
torch::Tensor gather(const std::vector<Trajectory>& data, const Picks& picks, Field field) {
  std::map<size_t, std::vector<size_t>> by_demo;
  for (size_t b = 0; b < picks.demo.size(); ++b) by_demo[picks.demo[b]].push_back(b);
  std::vector<torch::Tensor> parts;
  std::vector<int64_t> pos(picks.demo.size());
  int64_t next = 0;
  for (const auto& [demo, samples] : by_demo) {
    std::vector<torch::Tensor> idx;
    for (size_t b : samples) {
      idx.push_back(picks.idx[b]);
      pos[b] = next++;
    }
    parts.push_back(field(data[demo], demo).index_select(0, torch::cat(idx)));
  }
  auto all = torch::cat(parts);
  const int64_t k = picks.idx.front().size(0);
  auto shape = all.sizes().vec();
  shape[0] = static_cast<int64_t>(picks.demo.size());
  shape.insert(shape.begin() + 1, k);
  return all.reshape(shape).index_select(0, torch::tensor(pos, torch::kInt64));
}

std::vector<std::string> obs_keys(const std::vector<Trajectory>& data) {
  std::vector<std::string> keys;
  for (const auto& [key, x] : data.front().obs) keys.push_back(key);
  return keys;
}

}  // namespace

WindowBatch sample_windows(const std::vector<Trajectory>& data, int64_t batch, int64_t seq_len, core::Rng& rng) {
  const std::string where = "sample_windows";
  if (batch < 1) fail_input(where, "batch", "an integer >= 1", std::to_string(batch));
  if (seq_len < 1) fail_input(where, "seq_len", "an integer >= 1", std::to_string(seq_len));
  const auto starts = cumulative_lengths(data, where);
  Picks picks;
  for (int64_t b = 0; b < batch; ++b) {
    const auto [demo, start] = locate(starts, rng.uniform_int(0, starts.back() - 1));
    picks.demo.push_back(demo);
    // pad_seq_length: steps past the end repeat the last one.
    picks.idx.push_back(torch::arange(start, start + seq_len, torch::kInt64).clamp_max(data[demo].length() - 1));
  }
  WindowBatch out;
  for (const auto& key : obs_keys(data))
    out.obs[key] = gather(data, picks, [&](const Trajectory& t, size_t i) -> const torch::Tensor& {
      return key_of(t.obs, key, t, i, "obs", where);
    });
  out.actions = gather(data, picks, [](const Trajectory& t, size_t) -> const torch::Tensor& { return t.actions; })
                    .to(torch::kFloat32);
  return out;
}

TransitionBatch sample_transitions(const std::vector<Trajectory>& data, int64_t batch, core::Rng& rng) {
  const std::string where = "sample_transitions";
  if (batch < 1) fail_input(where, "batch", "an integer >= 1", std::to_string(batch));
  const auto starts = cumulative_lengths(data, where);
  for (size_t i = 0; i < data.size(); ++i) {
    const auto& t = data[i];
    if (t.length() == 0) continue;
    if (t.next_obs.empty()) fail_input(where, name_of(t, i) + ": next_obs", "loaded next observations", "none");
    if (!t.rewards.defined()) fail_input(where, name_of(t, i) + ": rewards", "[T] float32", "undefined");
    if (!t.dones.defined()) fail_input(where, name_of(t, i) + ": dones", "[T] float32", "undefined");
  }
  Picks picks;
  for (int64_t b = 0; b < batch; ++b) {
    const auto [demo, step] = locate(starts, rng.uniform_int(0, starts.back() - 1));
    picks.demo.push_back(demo);
    picks.idx.push_back(torch::full({1}, step, torch::kInt64));
  }
  // [B, 1, ...] -> [B, ...]
  auto rows = [&](auto field) { return gather(data, picks, field).squeeze(1); };
  TransitionBatch out;
  for (const auto& key : obs_keys(data)) {
    out.obs[key] = rows([&](const Trajectory& t, size_t i) -> const torch::Tensor& {
      return key_of(t.obs, key, t, i, "obs", where);
    });
    out.next_obs[key] = rows([&](const Trajectory& t, size_t i) -> const torch::Tensor& {
      return key_of(t.next_obs, key, t, i, "next_obs", where);
    });
  }
  out.actions = rows([](const Trajectory& t, size_t) -> const torch::Tensor& { return t.actions; }).to(torch::kFloat32);
  out.rewards = rows([](const Trajectory& t, size_t) -> const torch::Tensor& { return t.rewards; }).to(torch::kFloat32);
  out.dones = rows([](const Trajectory& t, size_t) -> const torch::Tensor& { return t.dones; }).to(torch::kFloat32);
  return out;
}

void check_data(const std::vector<Trajectory>& data, const std::vector<core::ObsSpec>& observations,
                int64_t action_dim, bool transitions, const std::string& where) {
  if (data.empty()) fail_input(where, "data", "at least one trajectory", "none");
  for (size_t i = 0; i < data.size(); ++i) {
    const auto& t = data[i];
    const std::string name = name_of(t, i);
    const auto& a = t.actions;
    if (!a.defined() || a.dim() != 2 || a.size(1) != action_dim || !a.is_floating_point())
      fail_input(where, name + ": actions", "[T, " + std::to_string(action_dim) + "] float",
                 a.defined() ? c10::str(a.sizes()) + " " + c10::toString(a.scalar_type()) : "undefined");
    const int64_t len = a.size(0);
    auto check_field = [&](const ObsMap& obs, const std::string& field) {
      for (const auto& k : observations) {
        std::vector<int64_t> want{len};
        want.insert(want.end(), k.shape.begin(), k.shape.end());
        const auto& x = key_of(obs, k.key, t, i, field, where);
        if (x.sizes() != torch::IntArrayRef(want))
          fail_input(where, name + ": " + field + "['" + k.key + "']", "shape " + c10::str(torch::IntArrayRef(want)),
                     c10::str(x.sizes()));
      }
    };
    check_field(t.obs, "obs");
    if (!transitions) continue;
    if (t.next_obs.empty()) fail_input(where, name + ": next_obs", "loaded next observations", "none");
    check_field(t.next_obs, "next_obs");
    for (const auto& [field, x] : {std::pair<std::string, torch::Tensor>{"rewards", t.rewards}, {"dones", t.dones}})
      if (!x.defined() || x.dim() != 1 || x.size(0) != len)
        fail_input(where, name + ": " + field, "shape [" + std::to_string(len) + "]",
                   x.defined() ? c10::str(x.sizes()) : "undefined");
  }
}

}  // namespace cec::baselines::robomimic
