// The Lift and Can tasks on MuJoCo: a Panda-kinematics arm under operational-space control at
// 20 Hz (25 physics steps of 2 ms), with RoboMimic's observation keys and success rules.
#pragma once
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cec/core/rng.h"
#include "envs/manip/osc_controller.h"
#include "envs/manip/scene.h"

namespace cec::envs::manip {

class OffscreenRenderer;

using Action = std::array<double, 7>;  // dx dy dz, axis-angle ax ay az, gripper (-1 open, +1 close)

// The camera observation keys, in the order they are rendered.
inline const std::array<std::string, 2> kCameras = {"agentview", "robot0_eye_in_hand"};

struct ManipEnvOptions {
  Task task = Task::Lift;
  int control_freq = 20;      // Hz; physics substeps per action = 1 / (control_freq * 0.002 s)
  int horizon = 500;          // RoboMimic MH rollout horizon
  bool cameras = false;       // render agentview_image and robot0_eye_in_hand_image
  int image_size = 84;        // square images
  OscOptions osc;
};

// One observation. low_dim: robot0_eef_pos (3), robot0_eef_quat (4, x y z w),
// robot0_gripper_qpos (2), object (Lift 10, Can 14). images: "<camera>_image" -> H*W*3 upright.
struct ManipObs {
  std::map<std::string, std::vector<double>> low_dim;
  std::map<std::string, std::vector<uint8_t>> images;
  int image_size = 0;
};

struct ManipStep {
  ManipObs obs;
  double reward = 0;     // sparse: 1 when the task is solved after this step
  bool success = false;
  bool done = false;     // success or horizon reached
};

class ManipEnv {
 public:
  explicit ManipEnv(ManipEnvOptions options = {});
  ~ManipEnv();
  ManipEnv(const ManipEnv&) = delete;
  ManipEnv& operator=(const ManipEnv&) = delete;

  // New episode: robot at robosuite's initial configuration (joints jittered by N(0, 0.02) as
  // robosuite's default initialisation noise), object placed at random as robosuite does (Lift's
  // cube: x, y within +-0.03 m, random yaw).
  ManipObs reset(core::Rng& rng);
  // One control step; the action is clipped to [-1, 1]; non-finite actions are an input error.
  ManipStep step(const Action& action);
  ManipObs observe();
  bool success() const;

  // robosuite-style flattened simulator state: [time, qpos (nq), qvel (nv)].
  std::vector<double> state() const;
  // Restores a state() vector (checked length and finiteness) and recomputes derived quantities.
  void set_state(const std::vector<double>& state);
  int state_size() const;

  // Privileged quantities for demonstrators and tests (world frame).
  Eigen::Vector3d eef_pos() const;
  Eigen::Matrix3d eef_rot() const;
  Eigen::Vector3d object_pos() const;
  Eigen::Quaterniond object_quat() const;
  Eigen::Vector3d object_vel() const;
  double object_half_size() const;  // Lift: cube half-size of this episode; Can: can radius
  double gripper_command() const { return gripper_cmd_; }
  // True when either finger pad touches the object.
  bool gripper_touching_object() const;
  bool object_grasped() const;  // both fingers touch the object

  // Places the object (free joint) at a pose with zero velocity, e.g. for hand-made test states.
  void place_object(const Eigen::Vector3d& pos, const Eigen::Quaterniond& quat);
  // Sets the finger joints and the gripper command (-1 open .. +1 closed) directly.
  void set_gripper(double command);

  // An image of `camera` at any size up to the off-screen buffer (e.g. for docs and videos).
  std::vector<uint8_t> render(const std::string& camera, int width, int height);

  const ManipEnvOptions& options() const { return options_; }
  int substeps() const { return substeps_; }
  int steps() const { return steps_; }  // control steps since reset
  const std::string& model_xml() const { return xml_; }
  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  OscController& controller() { return *osc_; }

 private:
  void physics_step(const Action& action, bool set_goal);
  void apply_gripper_command();

  ManipEnvOptions options_;
  std::string xml_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::unique_ptr<OscController> osc_;
  std::unique_ptr<OffscreenRenderer> renderer_;
  int substeps_ = 25, steps_ = 0;
  int site_ = -1, object_body_ = -1, object_geom_ = -1, object_qpos_ = -1, object_dof_ = -1;
  int finger_l_geom_ = -1, finger_r_geom_ = -1, finger_l_qpos_ = -1, finger_r_qpos_ = -1;
  double gripper_cmd_ = -1.0;
  double cube_half_ = Layout::kCubeHalfMax;
};

// Loads an MJCF document from memory; errors carry MuJoCo's message.
mjModel* load_model_from_xml(const std::string& xml);

}  // namespace cec::envs::manip
