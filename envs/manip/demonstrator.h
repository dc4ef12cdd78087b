// Scripted demonstrators of graded skill for Lift and Can: six operators (two each worse, okay,
// better) that differ in action noise, hesitation, regrasping and path efficiency.
#pragma once
#include <string>
#include <vector>

#include "cec/core/rng.h"
#include "envs/manip/manip_env.h"

namespace cec::envs::manip {

// How one operator behaves. All randomness comes from the Rng given to the demonstrator.
struct OperatorProfile {
  std::string name;            // RoboMimic MH filter key, e.g. "worse_operator_1"
  std::string skill;           // "worse", "okay" or "better"
  double speed = 1.0;          // largest position action magnitude (0..1]
  double gain = 1.0;           // proportional gain on the waypoint error (action per 0.05 m)
  double noise = 0.0;          // std of temporally correlated action noise
  double hesitation = 0.0;     // per-step probability of starting a pause
  int pause_min = 0, pause_max = 0;  // pause length range (control steps)
  double regrasp = 0.0;        // probability that a grasp is released and retried
  double grasp_slop = 0.0;     // std (m) of the horizontal grasp-point error
  double detour = 0.0;         // size (m) of a random detour waypoint on each transfer
  double tolerance = 0.01;     // waypoint reached when closer than this (m)
};

// The six operators of the multi-human style datasets, in order worse_1, worse_2, okay_1, okay_2,
// better_1, better_2.
std::vector<OperatorProfile> standard_operators();
const OperatorProfile& operator_by_name(const std::string& name);

// A scripted operator: a phase machine over waypoints computed from the privileged object pose.
class Demonstrator {
 public:
  Demonstrator(OperatorProfile profile, uint64_t seed);
  // Starts a new episode; call after env.reset().
  void reset(const ManipEnv& env);
  Action act(const ManipEnv& env);
  const OperatorProfile& profile() const { return profile_; }
  int regrasps() const { return regrasps_; }

 private:
  enum class Phase { Approach, Detour, Descend, Close, Lift, Transport, Lower, Release, Retreat };
  Action move_to(const ManipEnv& env, const Eigen::Vector3d& target, double gripper);
  void go(Phase p) { phase_ = p, phase_steps_ = 0; }

  OperatorProfile profile_;
  core::Rng rng_;
  Phase phase_ = Phase::Approach;
  int phase_steps_ = 0, pause_left_ = 0, regrasps_ = 0;
  double target_yaw_ = 0.0;
  Eigen::Vector3d grasp_offset_ = Eigen::Vector3d::Zero();  // horizontal slop of this grasp
  Eigen::Vector3d detour_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d place_xy_ = Eigen::Vector3d::Zero();      // Can: where to set the can down
  double eef_above_object_ = 0.0;                           // eef z - object z when grasped
  Eigen::Matrix<double, 6, 1> noise_ = Eigen::Matrix<double, 6, 1>::Zero();
  bool planned_regrasp_ = false;
};

}  // namespace cec::envs::manip
