// Lift and Can behind the envs::Env interface (the evaluator, the vector env and `cec eval` drive
// them like the maze tasks): observation fields under RoboMimic's key names (low-dim float32
// vectors, cameras as CHW uint8), a 7-D continuous action spec in [-1, 1], episodes reset from the
// EpisodeConfig seed alone.
#pragma once
#include <memory>
#include <string>

#include "envs/env.h"
#include "envs/manip/manip_env.h"

namespace cec::envs::manip {

// The YAML face of ManipEnvOptions (the `manip:` section of an eval config).
struct ManipTaskOptions {
  std::string task = "lift";  // lift | can
  int horizon = 500;          // RoboMimic MH rollout horizon (control steps)
  bool cameras = false;       // also agentview_image and robot0_eye_in_hand_image
  int image_size = 84;
  int control_freq = 20;

  template <class V>
  void fields(V& v) {
    v("task", task);
    v("horizon", horizon);
    v("cameras", cameras);
    v("image_size", image_size);
    v("control_freq", control_freq);
  }
  // Checked values as ManipEnvOptions; errors name `where` and the key.
  ManipEnvOptions env_options(const std::string& where) const;
};

// The low-dim observation keys in field order: robot0_eef_pos (3), robot0_eef_quat (4),
// robot0_gripper_qpos (2), object (Lift 10, Can 14).
const std::vector<std::string>& low_dim_keys();

class ManipTaskEnv : public Env {
 public:
  explicit ManipTaskEnv(const ManipEnvOptions& options);
  const Spec& spec() const override { return spec_; }
  // Resets from Rng(config.seed). Lift and Can have no difficulty knob: config.difficulty must be
  // NaN or 0 (an input error otherwise).
  const Observation& reset(const EpisodeConfig& config) override;
  // 7 floats [dx dy dz ax ay az gripper] (see manip_env.h), clipped to [-1, 1]; reward 1 and done
  // on success, done with timeout at the horizon.
  StepResult step(const envs::Action& action) override;
  const Observation& observation() const override { return obs_; }

  ManipEnv& manip() { return *env_; }
  const ManipEnv& manip() const { return *env_; }

 private:
  void write(const ManipObs& o);

  std::unique_ptr<ManipEnv> env_;
  Spec spec_;
  Observation obs_;
  int64_t steps_ = 0;
  double return_ = 0;
  bool done_ = true;
};

// The ManipTaskEnv under any wrappers, or nullptr when `env` is not one.
ManipTaskEnv* find_manip_env(Env& env);

}  // namespace cec::envs::manip
