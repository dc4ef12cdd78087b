// Vectorised env: parallel stepping with same-step auto-reset into preallocated batch tensors.
#include "envs/vector_env.h"

#include <cmath>
#include <cstring>

#include "cec/core/error.h"
#include "cec/core/rng.h"

namespace cec::envs {

namespace {
torch::ScalarType torch_dtype(DType d) { return d == DType::kUInt8 ? torch::kUInt8 : torch::kFloat32; }
}  // namespace

VectorEnv::VectorEnv(const Factory& make_env, const VectorEnvOptions& o) : options_(o) {
  if (o.num_envs < 1) fail_input("vector env options", "num_envs", "an integer >= 1", std::to_string(o.num_envs));
  if (o.threads < 1) fail_input("vector env options", "threads", "an integer >= 1", std::to_string(o.threads));
  for (int i = 0; i < o.num_envs; ++i) {
    envs_.push_back(make_env(i));
    check(envs_.back() != nullptr, "VectorEnv: the factory returned no env");
    const Spec& s = envs_.back()->spec();
    const Spec& s0 = envs_.front()->spec();
    check(s.num_actions == s0.num_actions && s.observations.size() == s0.observations.size(),
          "VectorEnv: env " + std::to_string(i) + " has another spec than env 0");
    for (size_t f = 0; f < s.observations.size(); ++f)
      check(s.observations[f].shape == s0.observations[f].shape && s.observations[f].dtype == s0.observations[f].dtype &&
                s.observations[f].name == s0.observations[f].name,
            "VectorEnv: env " + std::to_string(i) + " has another observation spec than env 0");
  }
  pool_ = std::make_unique<core::ThreadPool>(o.threads);
  next_episode_.assign(o.num_envs, 0);
  difficulty_.assign(o.num_envs, std::nan(""));
  const int64_t n = o.num_envs;
  for (const auto& f : spec().observations) {
    std::vector<int64_t> shape{n};
    shape.insert(shape.end(), f.shape.begin(), f.shape.end());
    obs_buffers_.push_back(torch::zeros(shape, torch::TensorOptions().dtype(torch_dtype(f.dtype))));
    batch_.obs[f.name] = obs_buffers_.back();
  }
  batch_.reward = torch::zeros({n}, torch::kFloat32);
  batch_.done = torch::zeros({n}, torch::kBool);
  batch_.success = torch::zeros({n}, torch::kBool);
  batch_.timeout = torch::zeros({n}, torch::kBool);
  batch_.first = torch::zeros({n}, torch::kBool);
  batch_.info.assign(n, StepInfo{});
  batch_.episode_index.assign(n, 0);
}

void VectorEnv::write_obs(int i, const Observation& o) {
  for (size_t f = 0; f < obs_buffers_.size(); ++f) {
    const size_t bytes = spec().observations[f].bytes();
    std::memcpy(static_cast<uint8_t*>(obs_buffers_[f].data_ptr()) + bytes * i, o.data(f), bytes);
  }
}

EpisodeConfig VectorEnv::next_config(int i) {
  EpisodeConfig c;
  c.seed = core::mix_seed(core::mix_seed(options_.seed, static_cast<uint64_t>(i)), static_cast<uint64_t>(next_episode_[i]));
  c.difficulty = difficulty_[i];
  batch_.episode_index[i] = next_episode_[i]++;
  return c;
}

void VectorEnv::set_difficulty(int i, double difficulty) {
  check(i >= 0 && i < size(), "VectorEnv::set_difficulty: env index out of range");
  difficulty_[i] = difficulty;
}

const VectorBatch& VectorEnv::reset() {
  std::fill(next_episode_.begin(), next_episode_.end(), 0);
  auto* reward = batch_.reward.data_ptr<float>();
  auto* done = batch_.done.data_ptr<bool>();
  auto* success = batch_.success.data_ptr<bool>();
  auto* timeout = batch_.timeout.data_ptr<bool>();
  auto* first = batch_.first.data_ptr<bool>();
  pool_->parallel_for(size(), [&](int64_t i) {
    const Observation& o = envs_[i]->reset(next_config(static_cast<int>(i)));
    write_obs(static_cast<int>(i), o);
    reward[i] = 0, done[i] = success[i] = timeout[i] = false, first[i] = true;
    batch_.info[i] = StepInfo{};
  });
  return batch_;
}

const VectorBatch& VectorEnv::step(const std::vector<int64_t>& actions) {
  if (static_cast<int>(actions.size()) != size())
    fail_input("VectorEnv::step", "actions", std::to_string(size()) + " actions (one per env)",
               std::to_string(actions.size()));
  for (int i = 0; i < size(); ++i) check_action(spec(), actions[i], "VectorEnv::step (env " + std::to_string(i) + ")");
  auto* reward = batch_.reward.data_ptr<float>();
  auto* done = batch_.done.data_ptr<bool>();
  auto* success = batch_.success.data_ptr<bool>();
  auto* timeout = batch_.timeout.data_ptr<bool>();
  auto* first = batch_.first.data_ptr<bool>();
  pool_->parallel_for(size(), [&](int64_t i) {
    const StepResult r = envs_[i]->step(actions[i]);
    reward[i] = r.reward, done[i] = r.done, success[i] = r.success, timeout[i] = r.info.timeout;
    batch_.info[i] = r.info;
    first[i] = r.done;
    write_obs(static_cast<int>(i), r.done ? envs_[i]->reset(next_config(static_cast<int>(i))) : *r.obs);
  });
  return batch_;
}

const VectorBatch& VectorEnv::step(const torch::Tensor& actions_n) {
  if (actions_n.dim() != 1 || actions_n.size(0) != size() || actions_n.is_floating_point())
    fail_input("VectorEnv::step", "actions", "an integer tensor of shape [" + std::to_string(size()) + "]",
               std::string(actions_n.is_floating_point() ? "a floating tensor" : "an integer tensor") + " of " +
                   std::to_string(actions_n.dim()) + " dims");
  const torch::Tensor a = actions_n.to(torch::kCPU, torch::kInt64).contiguous();
  const int64_t* p = a.data_ptr<int64_t>();
  return step(std::vector<int64_t>(p, p + size()));
}

}  // namespace cec::envs
