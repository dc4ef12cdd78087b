// Scripted demonstrators (see demonstrator.h). Each phase drives the end effector toward one
// waypoint with a saturated proportional action; skill shows in how cleanly that is done.
#include "envs/manip/demonstrator.h"

#include <algorithm>
#include <cmath>

#include "cec/core/error.h"

namespace cec::envs::manip {
namespace {

constexpr double kHover = 0.08;         // approach height above the grasp point (m)
constexpr double kCanGraspAbove = 0.02;  // grasp the can a little above its centre
constexpr double kCanTransportZ = 1.05;  // eef height while carrying the can over the walls
constexpr int kCloseSteps = 10;          // the gripper closes fully in 8 control steps
constexpr int kReleaseSteps = 8;

double wrap_angle(double a) { return std::remainder(a, 2.0 * M_PI); }

// Gripper pointing down with the finger axis (eef y) at angle phi in the horizontal plane.
Eigen::Matrix3d down_rotation(double phi) {
  Eigen::Matrix3d r;
  r.col(1) = Eigen::Vector3d(std::cos(phi), std::sin(phi), 0);
  r.col(2) = Eigen::Vector3d(0, 0, -1);
  r.col(0) = r.col(1).cross(r.col(2));
  return r;
}

double finger_axis_angle(const ManipEnv& env) {
  const Eigen::Vector3d y = env.eef_rot().col(1);
  return std::atan2(y.y(), y.x());
}

OperatorProfile make(std::string name, std::string skill, double speed, double gain, double noise,
                     double hesitation, int pause_min, int pause_max, double regrasp, double slop,
                     double detour, double tol) {
  OperatorProfile p;
  p.name = std::move(name);
  p.skill = std::move(skill);
  p.speed = speed, p.gain = gain, p.noise = noise, p.hesitation = hesitation;
  p.pause_min = pause_min, p.pause_max = pause_max, p.regrasp = regrasp, p.grasp_slop = slop;
  p.detour = detour, p.tolerance = tol;
  return p;
}

}  // namespace

std::vector<OperatorProfile> standard_operators() {
  //           name                skill    speed gain noise hesit pause   regr  slop   detour tol
  return {make("worse_operator_1", "worse", 0.55, 0.7, 0.12, 0.05, 5, 15, 0.35, 0.006, 0.10, 0.010),
          make("worse_operator_2", "worse", 0.60, 0.6, 0.10, 0.06, 4, 12, 0.30, 0.007, 0.12, 0.010),
          make("okay_operator_1", "okay", 0.70, 1.0, 0.08, 0.02, 3, 8, 0.12, 0.004, 0.05, 0.009),
          make("okay_operator_2", "okay", 0.75, 0.9, 0.07, 0.025, 3, 6, 0.10, 0.004, 0.06, 0.009),
          make("better_operator_1", "better", 1.0, 1.5, 0.02, 0.0, 0, 0, 0.0, 0.002, 0.0, 0.008),
          make("better_operator_2", "better", 0.95, 1.4, 0.03, 0.0, 0, 0, 0.0, 0.002, 0.0, 0.008)};
}

const OperatorProfile& operator_by_name(const std::string& name) {
  static const std::vector<OperatorProfile> ops = standard_operators();
  for (const auto& op : ops)
    if (op.name == name) return op;
  std::string names;
  for (const auto& op : ops) names += (names.empty() ? "" : ", ") + op.name;
  fail_input("operator_by_name", "operator", "one of " + names, "'" + name + "'");
}

Demonstrator::Demonstrator(OperatorProfile profile, uint64_t seed)
    : profile_(std::move(profile)), rng_(seed) {}

void Demonstrator::reset(const ManipEnv& env) {
  go(Phase::Approach);
  pause_left_ = 0;
  regrasps_ = 0;
  noise_.setZero();
  planned_regrasp_ = rng_.bernoulli(profile_.regrasp);
  grasp_offset_ = {rng_.normal(0, profile_.grasp_slop), rng_.normal(0, profile_.grasp_slop), 0};
  const double a = rng_.uniform() * 2.0 * M_PI;
  detour_ = profile_.detour * Eigen::Vector3d(std::cos(a), std::sin(a), 0.5);
  if (profile_.detour > 0) go(Phase::Detour);
  const double r = Layout::kBinInnerHalf - Layout::kCanRadius - 0.04;
  place_xy_ = {Layout::kBinX + (2 * rng_.uniform() - 1) * r,
               Layout::kTargetBinY + (2 * rng_.uniform() - 1) * r, 0};
  // Finger axis across two faces of the cube, the one nearest the current gripper yaw; the can is
  // round, so keep the current yaw.
  const double current = finger_axis_angle(env);
  target_yaw_ = current;
  if (env.options().task == Task::Lift) {
    const Eigen::Vector3d x = env.object_quat().toRotationMatrix().col(0);
    const double face = std::atan2(x.y(), x.x());
    const double k = std::round(wrap_angle(current - face) / (M_PI / 2));
    target_yaw_ = face + k * M_PI / 2;
  }
}

Action Demonstrator::move_to(const ManipEnv& env, const Eigen::Vector3d& target, double gripper) {
  Action a{};
  Eigen::Vector3d dp = profile_.gain * (target - env.eef_pos()) / 0.05;
  const double peak = dp.cwiseAbs().maxCoeff();
  if (peak > profile_.speed) dp *= profile_.speed / peak;
  const Eigen::Vector3d dr =
      matrix_to_axis_angle(down_rotation(target_yaw_) * env.eef_rot().transpose()) / 0.5;
  // Correlated noise: a hand drifting for a few steps rather than white jitter.
  for (int i = 0; i < 6; ++i) noise_(i) = 0.8 * noise_(i) + 0.6 * rng_.normal(0, profile_.noise);
  for (int i = 0; i < 3; ++i) {
    a[i] = dp(i) + noise_(i);
    a[3 + i] = std::clamp(dr(i), -1.0, 1.0) + noise_(3 + i);
  }
  a[6] = gripper;
  for (double& v : a) v = std::clamp(v, -1.0, 1.0);
  return a;
}

Action Demonstrator::act(const ManipEnv& env) {
  const bool lift = env.options().task == Task::Lift;
  const Eigen::Vector3d obj = env.object_pos(), eef = env.eef_pos();
  const Eigen::Vector3d grasp = obj + grasp_offset_ + Eigen::Vector3d(0, 0, lift ? 0 : kCanGraspAbove);
  const double held_gripper =
      (phase_ == Phase::Close || phase_ == Phase::Lift || phase_ == Phase::Transport ||
       phase_ == Phase::Lower) ? 1.0 : -1.0;
  ++phase_steps_;
  if (pause_left_ > 0 || (profile_.hesitation > 0 && rng_.bernoulli(profile_.hesitation))) {
    if (pause_left_ == 0)
      pause_left_ = static_cast<int>(rng_.uniform_int(profile_.pause_min, profile_.pause_max));
    --pause_left_;
    return move_to(env, eef, held_gripper);
  }
  const double tol = profile_.tolerance;
  switch (phase_) {
    case Phase::Detour: {
      const Eigen::Vector3d hover = grasp + Eigen::Vector3d(0, 0, kHover);
      const Eigen::Vector3d waypoint = 0.5 * (eef + hover) + detour_;
      if ((waypoint - eef).norm() < 3 * tol || phase_steps_ > 40) go(Phase::Approach);
      return move_to(env, waypoint, -1);
    }
    case Phase::Approach: {
      const Eigen::Vector3d hover = grasp + Eigen::Vector3d(0, 0, kHover);
      const double yaw_err = std::abs(wrap_angle(finger_axis_angle(env) - target_yaw_));
      if (((hover - eef).norm() < 2 * tol && yaw_err < 0.08) || phase_steps_ > 150)
        go(Phase::Descend);
      return move_to(env, hover, -1);
    }
    case Phase::Descend:
      if ((grasp - eef).norm() < tol || phase_steps_ > 60) go(Phase::Close);
      return move_to(env, grasp, -1);
    case Phase::Close:
      if (phase_steps_ >= kCloseSteps) {
        eef_above_object_ = eef.z() - obj.z();
        if (planned_regrasp_) {  // not happy with this grasp: let go and try again
          planned_regrasp_ = false;
          ++regrasps_;
          go(Phase::Release);
        } else {
          go(Phase::Lift);
        }
      }
      return move_to(env, grasp, 1);
    case Phase::Lift: {
      const double z = lift ? Layout::kTableTop + 0.15 : kCanTransportZ;
      const Eigen::Vector3d up(eef.x(), eef.y(), z);
      if (phase_steps_ > 8 && !env.object_grasped()) {  // it slipped: open and start over
        ++regrasps_;
        go(Phase::Release);
      } else if (!lift && std::abs(z - eef.z()) < 2 * tol) {
        go(Phase::Transport);
      }
      return move_to(env, up, 1);
    }
    case Phase::Transport: {
      const Eigen::Vector3d goal(place_xy_.x(), place_xy_.y(), kCanTransportZ);
      if (!env.object_grasped()) {
        ++regrasps_;
        go(Phase::Release);
      } else if ((goal - eef).head<2>().norm() < 1.5 * tol) {
        go(Phase::Lower);
      }
      return move_to(env, goal, 1);
    }
    case Phase::Lower: {
      const double z = Layout::kBinFloorTop + Layout::kCanHalfHeight + 0.01 + eef_above_object_;
      const Eigen::Vector3d goal(place_xy_.x(), place_xy_.y(), z);
      if (std::abs(goal.z() - eef.z()) < tol || phase_steps_ > 60) go(Phase::Release);
      return move_to(env, goal, 1);
    }
    case Phase::Release:
      if (phase_steps_ >= kReleaseSteps) go(Phase::Retreat);
      return move_to(env, eef, -1);
    case Phase::Retreat: {
      const Eigen::Vector3d up(eef.x(), eef.y(), std::max(eef.z(), obj.z() + 0.2));
      if (phase_steps_ > 6 && !env.success()) {
        grasp_offset_ = {rng_.normal(0, profile_.grasp_slop), rng_.normal(0, profile_.grasp_slop),
                         0};
        go(Phase::Approach);
      }
      return move_to(env, up, -1);
    }
  }
  return move_to(env, eef, -1);
}

}  // namespace cec::envs::manip
