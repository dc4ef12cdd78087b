// Vectorised env: parallel stepping with same-step auto-reset into preallocated batch tensors, the
// next-episode hook and the finished-episode reports.
#include "envs/vector_env.h"

#include <cmath>
#include <cstring>

#include "cec/core/error.h"
#include "cec/core/rng.h"
#include "cec/core/torch_dtype.h"

namespace cec::envs {

namespace {
// Adds one step to the running episode's tallies.
void tally(FinishedEpisode& e, const StepResult& r) {
  e.ret += r.reward;
  e.raw_return += r.info.raw_reward;
  ++e.length;
  e.difficulty = r.info.difficulty;
}

bool same_spec(const Spec& a, const Spec& b) {
  if (a.action.num_actions != b.action.num_actions || a.action.dim != b.action.dim ||
      a.observations.size() != b.observations.size())
    return false;
  for (size_t f = 0; f < a.observations.size(); ++f)
    if (a.observations[f].shape != b.observations[f].shape || a.observations[f].dtype != b.observations[f].dtype ||
        a.observations[f].key != b.observations[f].key)
      return false;
  return true;
}
}  // namespace

VectorEnv::VectorEnv(const Factory& make_env, const VectorEnvOptions& o) : options_(o) {
  if (o.num_envs < 1) fail_input("vector env options", "num_envs", "an integer >= 1", std::to_string(o.num_envs));
  if (o.threads < 1) fail_input("vector env options", "threads", "an integer >= 1", std::to_string(o.threads));
  if (o.first_index < 0)
    fail_input("vector env options", "first_index", "an integer >= 0", std::to_string(o.first_index));
  for (int i = 0; i < o.num_envs; ++i) {
    envs_.push_back(make_env(i));
    check(envs_.back() != nullptr, "VectorEnv: the factory returned no env");
    check(same_spec(envs_.back()->spec(), envs_.front()->spec()),
          "VectorEnv: env " + std::to_string(i) + " has another observation or action spec than env 0");
  }
  pool_ = std::make_unique<core::ThreadPool>(o.threads);
  next_episode_.assign(o.num_envs, 0);
  difficulty_.assign(o.num_envs, std::nan(""));
  running_.assign(o.num_envs, FinishedEpisode{});
  active_.assign(o.num_envs, 1);
  const int64_t n = o.num_envs;
  for (const auto& f : spec().observations) {
    std::vector<int64_t> shape{n};
    shape.insert(shape.end(), f.shape.begin(), f.shape.end());
    obs_buffers_.push_back(torch::zeros(shape, torch::TensorOptions().dtype(core::to_torch(f.dtype))));
    batch_.obs[f.key] = obs_buffers_.back();
  }
  batch_.reward = torch::zeros({n}, torch::kFloat32);
  batch_.raw_reward = torch::zeros({n}, torch::kFloat32);
  batch_.done = torch::zeros({n}, torch::kBool);
  batch_.success = torch::zeros({n}, torch::kBool);
  batch_.timeout = torch::zeros({n}, torch::kBool);
  batch_.first = torch::zeros({n}, torch::kBool);
  batch_.active = torch::ones({n}, torch::kBool);
  batch_.info.assign(n, StepInfo{});
  batch_.episode_index.assign(n, 0);
}

void VectorEnv::write_obs(int i, const Observation& o) {
  for (size_t f = 0; f < obs_buffers_.size(); ++f) {
    const size_t bytes = spec().observations[f].bytes();
    std::memcpy(static_cast<uint8_t*>(obs_buffers_[f].data_ptr()) + bytes * i, o.data(f), bytes);
  }
}

uint64_t VectorEnv::episode_seed(int i, int64_t k) const {
  return core::mix_seed(core::mix_seed(options_.seed, static_cast<uint64_t>(options_.first_index + i)),
                        static_cast<uint64_t>(k));
}

int VectorEnv::active_count() const {
  int n = 0;
  for (char a : active_) n += a;
  return n;
}

bool VectorEnv::begin_episode(int i, int64_t k, const FinishedEpisode* last, bool ask_hook) {
  EpisodeConfig c;
  c.seed = episode_seed(i, k);
  c.difficulty = difficulty_[i];
  if (ask_hook && hook_ && !hook_(i, k, last, c)) {
    active_[i] = 0;
    batch_.active.data_ptr<bool>()[i] = false;
    return false;
  }
  next_episode_[i] = k + 1;
  batch_.episode_index[i] = k;
  running_[i] = FinishedEpisode{};
  running_[i].env = i;
  running_[i].episode = k;
  running_[i].seed = c.seed;
  write_obs(i, envs_[i]->reset(c));
  batch_.first.data_ptr<bool>()[i] = true;
  return true;
}

void VectorEnv::set_difficulty(int i, double difficulty) {
  check(i >= 0 && i < size(), "VectorEnv::set_difficulty: env index out of range");
  difficulty_[i] = difficulty;
}

const VectorBatch& VectorEnv::reset() {
  std::fill(active_.begin(), active_.end(), 1);
  batch_.active.fill_(true);
  batch_.reward.zero_(), batch_.raw_reward.zero_();
  batch_.done.fill_(false), batch_.success.fill_(false), batch_.timeout.fill_(false);
  batch_.finished.clear();
  pool_->parallel_for(size(), [&](int64_t i) {
    batch_.info[i] = StepInfo{};
    begin_episode(static_cast<int>(i), 0, nullptr);
  });
  return batch_;
}

const VectorBatch& VectorEnv::restart() {
  batch_.reward.zero_(), batch_.raw_reward.zero_();
  batch_.done.fill_(false), batch_.success.fill_(false), batch_.timeout.fill_(false);
  batch_.finished.clear();
  pool_->parallel_for(size(), [&](int64_t i) {
    if (!active_[i]) return;
    batch_.info[i] = StepInfo{};
    begin_episode(static_cast<int>(i), next_episode_[i], nullptr);
  });
  return batch_;
}

const VectorBatch& VectorEnv::step(const std::vector<int64_t>& actions) {
  return step(std::vector<Action>(actions.begin(), actions.end()));
}

const VectorBatch& VectorEnv::step(const std::vector<Action>& actions) {
  if (static_cast<int>(actions.size()) != size())
    fail_input("VectorEnv::step", "actions", std::to_string(size()) + " actions (one per env)",
               std::to_string(actions.size()));
  for (int i = 0; i < size(); ++i)
    if (active_[i]) check_action(spec(), actions[i], "VectorEnv::step (env " + std::to_string(i) + ")");
  return step_checked(actions);
}

const VectorBatch& VectorEnv::step_checked(const std::vector<Action>& actions) {
  auto* reward = batch_.reward.data_ptr<float>();
  auto* raw = batch_.raw_reward.data_ptr<float>();
  auto* done = batch_.done.data_ptr<bool>();
  auto* success = batch_.success.data_ptr<bool>();
  auto* timeout = batch_.timeout.data_ptr<bool>();
  auto* first = batch_.first.data_ptr<bool>();
  std::vector<char> ended(size(), 0);
  std::vector<FinishedEpisode> finished(size());
  pool_->parallel_for(size(), [&](int64_t i) {
    if (!active_[i]) {
      done[i] = success[i] = timeout[i] = first[i] = false;
      reward[i] = raw[i] = 0;
      return;
    }
    const StepResult r = envs_[i]->step(actions[i]);
    reward[i] = r.reward, raw[i] = static_cast<float>(r.info.raw_reward);
    done[i] = r.done, success[i] = r.success, timeout[i] = r.info.timeout;
    batch_.info[i] = r.info;
    first[i] = false;
    FinishedEpisode& e = running_[i];
    tally(e, r);
    if (!r.done) {
      write_obs(static_cast<int>(i), *r.obs);
      return;
    }
    e.success = r.success;
    e.timeout = r.info.timeout;
    finished[i] = e;
    ended[i] = 1;
    begin_episode(static_cast<int>(i), e.episode + 1, &finished[i]);
  });
  batch_.finished.clear();
  for (int i = 0; i < size(); ++i)
    if (ended[i]) batch_.finished.push_back(finished[i]);
  return batch_;
}

const VectorBatch& VectorEnv::step(const torch::Tensor& actions_n) {
  const ActionSpec& as = spec().action;
  std::vector<Action> actions;
  actions.reserve(size());
  if (!as.continuous()) {
    if (actions_n.dim() != 1 || actions_n.size(0) != size() || actions_n.is_floating_point())
      fail_input("VectorEnv::step", "actions", "an integer tensor of shape [" + std::to_string(size()) + "]",
                 std::string(actions_n.is_floating_point() ? "a floating tensor" : "an integer tensor") + " of " +
                     std::to_string(actions_n.dim()) + " dims");
    const torch::Tensor a = actions_n.to(torch::kCPU, torch::kInt64).contiguous();
    const int64_t* p = a.data_ptr<int64_t>();
    for (int i = 0; i < size(); ++i) actions.emplace_back(p[i]);
  } else {
    if (actions_n.dim() != 2 || actions_n.size(0) != size() || actions_n.size(1) != as.dim ||
        !actions_n.is_floating_point()) {
      std::string found = std::string(actions_n.is_floating_point() ? "a floating" : "an integer") + " tensor [";
      for (int64_t d = 0; d < actions_n.dim(); ++d) found += (d ? ", " : "") + std::to_string(actions_n.size(d));
      fail_input("VectorEnv::step", "actions",
                 "a floating tensor [" + std::to_string(size()) + ", " + std::to_string(as.dim) + "] of " + as.describe(),
                 found + "]");
    }
    const torch::Tensor a = actions_n.to(torch::kCPU, torch::kFloat32).contiguous();
    const float* p = a.data_ptr<float>();
    for (int i = 0; i < size(); ++i) actions.emplace_back(std::vector<float>(p + i * as.dim, p + (i + 1) * as.dim));
  }
  return step(actions);
}

void VectorEnv::replay(int i, int64_t k, double difficulty, const std::vector<Action>& actions,
                       const std::function<void(size_t, const StepResult*)>& on_obs) {
  check(i >= 0 && i < size(), "VectorEnv::replay: env index out of range");
  const double keep = difficulty_[i];
  difficulty_[i] = difficulty;
  active_[i] = 1;
  batch_.active.data_ptr<bool>()[i] = true;
  begin_episode(i, k, nullptr, /*ask_hook=*/false);
  difficulty_[i] = keep;
  if (on_obs) on_obs(0, nullptr);
  for (size_t t = 0; t < actions.size(); ++t) {
    check_action(spec(), actions[t], "VectorEnv::replay (env " + std::to_string(i) + ")");
    const StepResult r = envs_[i]->step(actions[t]);
    check(!r.done, "VectorEnv::replay: env " + std::to_string(i) +
                       " ended its episode while replaying (the env is not deterministic per seed?)");
    tally(running_[i], r);
    write_obs(i, *r.obs);
    batch_.first.data_ptr<bool>()[i] = false;
    if (on_obs) on_obs(t + 1, &r);
  }
}

}  // namespace cec::envs
