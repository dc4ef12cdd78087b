// Lift and Can as envs::Env (see manip_task_env.h).
#include "envs/manip/manip_task_env.h"

#include <algorithm>
#include <cmath>

#include "cec/core/error.h"
#include "envs/wrappers.h"

namespace cec::envs::manip {

ManipEnvOptions ManipTaskOptions::env_options(const std::string& where) const {
  ManipEnvOptions o;
  o.task = task_from_name(task, where + ": manip.task");
  o.horizon = horizon;
  o.cameras = cameras;
  o.image_size = image_size;
  o.control_freq = control_freq;
  return o;  // ManipEnv checks the numbers
}

const std::vector<std::string>& low_dim_keys() {
  static const std::vector<std::string> keys = {"robot0_eef_pos", "robot0_eef_quat", "robot0_gripper_qpos", "object"};
  return keys;
}

ManipTaskEnv::ManipTaskEnv(const ManipEnvOptions& options) : env_(std::make_unique<ManipEnv>(options)) {
  spec_.task = task_name(options.task);
  const ManipObs o = env_->observe();
  for (const auto& key : low_dim_keys())
    spec_.observations.push_back({key, {static_cast<int64_t>(o.low_dim.at(key).size())}, core::DType::kFloat32});
  if (options.cameras)
    for (const auto& cam : kCameras)
      spec_.observations.push_back({cam + "_image", {3, options.image_size, options.image_size}, core::DType::kUInt8});
  spec_.action = ActionSpec::box(7, -1.0f, 1.0f, {"dx", "dy", "dz", "ax", "ay", "az", "gripper"});
  spec_.horizon = options.horizon;
  obs_ = make_observation(spec_);
  write(o);
}

void ManipTaskEnv::write(const ManipObs& o) {
  for (size_t f = 0; f < spec_.observations.size(); ++f) {
    const core::ObsSpec& s = spec_.observations[f];
    if (s.dtype == core::DType::kFloat32) {
      const std::vector<double>& v = o.low_dim.at(s.key);
      float* dst = reinterpret_cast<float*>(obs_.data(f));
      for (size_t i = 0; i < v.size(); ++i) dst[i] = static_cast<float>(v[i]);
      continue;
    }
    // HWC (as rendered and as RoboMimic stores it) -> CHW (as the policy reads it).
    const std::vector<uint8_t>& hwc = o.images.at(s.key);
    const int64_t n = s.shape[1] * s.shape[2];
    uint8_t* dst = obs_.data(f);
    for (int64_t p = 0; p < n; ++p)
      for (int c = 0; c < 3; ++c) dst[c * n + p] = hwc[p * 3 + c];
  }
}

const Observation& ManipTaskEnv::reset(const EpisodeConfig& config) {
  if (!std::isnan(config.difficulty) && config.difficulty != 0.0)
    fail_input("ManipTaskEnv (" + spec_.task + ")", "difficulty", "none (NaN or 0: the task has no levels)",
               std::to_string(config.difficulty));
  core::Rng rng(config.seed);
  write(env_->reset(rng));
  steps_ = 0;
  return_ = 0;
  done_ = false;
  return obs_;
}

StepResult ManipTaskEnv::step(const envs::Action& action) {
  check_action(spec_, action, "ManipTaskEnv (" + spec_.task + ")");
  check(!done_, "ManipTaskEnv::step: the episode is over; call reset() first");
  manip::Action a;
  for (int i = 0; i < 7; ++i)
    a[i] = std::clamp(static_cast<double>(action.values[i]), static_cast<double>(spec_.action.low[i]),
                      static_cast<double>(spec_.action.high[i]));
  const ManipStep s = env_->step(a);
  write(s.obs);
  ++steps_;
  StepResult r;
  r.obs = &obs_;
  r.success = s.success;
  r.reward = static_cast<float>(s.reward);
  return_ += s.reward;
  r.done = done_ = s.done;
  r.info.timeout = s.done && !s.success;
  r.info.episode_step = steps_;
  r.info.raw_reward = s.reward;
  r.info.episode_return = return_;
  r.info.difficulty = 0;
  return r;
}

ManipTaskEnv* find_manip_env(Env& env) {
  Env* e = &env;
  while (true) {
    if (auto* m = dynamic_cast<ManipTaskEnv*>(e)) return m;
    auto* w = dynamic_cast<Wrapper*>(e);
    if (!w) return nullptr;
    e = &w->inner();
  }
}

}  // namespace cec::envs::manip
