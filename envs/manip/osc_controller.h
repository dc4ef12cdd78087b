// Operational-space pose controller (robosuite's OSC_POSE): a 6-D delta action sets a goal pose
// once per control step; joint torques toward it are recomputed at every physics step.
#pragma once
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <array>
#include <vector>

namespace cec::envs::manip {

struct OscOptions {
  double kp = 150.0;             // stiffness, position and orientation (robosuite default)
  double damping_ratio = 1.0;    // kd = 2 * sqrt(kp) * damping_ratio
  double kp_null = 10.0;         // nullspace pull toward the initial joint configuration
  double pos_scale = 0.05;       // action 1 -> 0.05 m of goal offset
  double ori_scale = 0.5;        // action 1 -> 0.5 rad of goal rotation (axis-angle)
};

// The first 7 degrees of freedom of the model are the arm's, and `site` is the end effector.
class OscController {
 public:
  OscController(const mjModel* m, int site, OscOptions options = {});

  // Sets the goal from the current pose: position + delta[0:3] * pos_scale, orientation rotated
  // (in the world frame) by the axis-angle delta[3:6] * ori_scale. Inputs are clipped to [-1, 1].
  void set_goal(const mjData* d, const double* delta6);
  void set_nullspace_target(const std::array<double, 7>& q) { q_null_ = q; }
  // Writes the 7 joint torques (gravity and Coriolis compensated, clipped to the actuator ranges)
  // into d->ctrl[0:7]. Needs positions and velocities computed (after mj_step1 or mj_forward).
  void compute_torques(const mjModel* m, mjData* d);

  const Eigen::Vector3d& goal_pos() const { return goal_pos_; }
  const Eigen::Matrix3d& goal_rot() const { return goal_rot_; }
  const OscOptions& options() const { return options_; }

 private:
  int site_;
  OscOptions options_;
  Eigen::Vector3d goal_pos_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d goal_rot_ = Eigen::Matrix3d::Identity();
  std::array<double, 7> q_null_{};
  std::array<double, 7> torque_lo_{}, torque_hi_{};
  std::vector<double> jacp_, jacr_, full_m_;  // scratch buffers reused every physics step
};

// robosuite's orientation error: half the sum of cross products of current and desired axes, a
// rotation vector that takes `current` toward `desired` (exact direction, magnitude ~ sin angle).
Eigen::Vector3d orientation_error(const Eigen::Matrix3d& desired, const Eigen::Matrix3d& current);
// Rotation matrix of an axis-angle vector (angle = norm).
Eigen::Matrix3d axis_angle_to_matrix(const Eigen::Vector3d& aa);
// Axis-angle vector of a rotation matrix (angle in [0, pi]).
Eigen::Vector3d matrix_to_axis_angle(const Eigen::Matrix3d& r);

}  // namespace cec::envs::manip
