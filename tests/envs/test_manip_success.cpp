// Success rules of Lift and Can on hand-placed states, and the observation conventions
// (RoboMimic keys, sizes, x y z w quaternions, relative positions).
#include <catch2/catch.hpp>

#include "envs/manip/manip_env.h"

using namespace cec::envs::manip;

namespace {

ManipEnvOptions options(Task task) {
  ManipEnvOptions o;
  o.task = task;
  return o;
}

// Drives the gripper to `target` (pointing down as at reset) with the controller.
void drive_to(ManipEnv& env, const Eigen::Vector3d& target, double gripper) {
  const Eigen::Matrix3d r = env.eef_rot();
  for (int t = 0; t < 60; ++t) {
    const Eigen::Vector3d e = (target - env.eef_pos()) / 0.05;
    const Eigen::Vector3d w = matrix_to_axis_angle(r * env.eef_rot().transpose()) / 0.5;
    env.step({e.x(), e.y(), e.z(), w.x(), w.y(), w.z(), gripper});
  }
}

}  // namespace

TEST_CASE("manip lift: success only when the cube is more than 0.04 m above the table", "[manip]") {
  ManipEnv env(options(Task::Lift));
  cec::core::Rng rng(1);
  env.reset(rng);
  const double h = env.object_half_size();
  CHECK(h >= Layout::kCubeHalfMin);
  CHECK(h <= Layout::kCubeHalfMax);
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  env.place_object({0, 0, Layout::kTableTop + h}, q);
  CHECK_FALSE(env.success());
  env.place_object({0, 0, Layout::kTableTop + 0.035}, q);
  CHECK_FALSE(env.success());
  env.place_object({0, 0, Layout::kTableTop + 0.045}, q);
  CHECK(env.success());
  // A cube resting on the table after physics stays unsolved.
  env.place_object({0.01, -0.01, Layout::kTableTop + h + 0.002}, q);
  for (int t = 0; t < 5; ++t) CHECK_FALSE(env.step({0, 0, 0, 0, 0, 0, -1}).success);
}

TEST_CASE("manip lift: placement follows robosuite's ranges", "[manip]") {
  ManipEnv env(options(Task::Lift));
  cec::core::Rng rng(2);
  double min_yaw = 10, max_yaw = -10;
  for (int e = 0; e < 30; ++e) {
    env.reset(rng);
    const Eigen::Vector3d p = env.object_pos();
    CHECK(std::abs(p.x()) <= Layout::kCubeXYRange);
    CHECK(std::abs(p.y()) <= Layout::kCubeXYRange);
    CHECK(p.z() == Approx(Layout::kTableTop + env.object_half_size() + Layout::kCubeDropClearance));
    const Eigen::Vector3d x = env.object_quat().toRotationMatrix().col(0);
    const double yaw = std::atan2(x.y(), x.x());
    min_yaw = std::min(min_yaw, yaw), max_yaw = std::max(max_yaw, yaw);
  }
  CHECK(max_yaw - min_yaw > 3.0);  // random yaw over the whole circle
}

TEST_CASE("manip lift: observation keys and conventions", "[manip]") {
  ManipEnv env(options(Task::Lift));
  cec::core::Rng rng(3);
  const ManipObs obs = env.reset(rng);
  REQUIRE(obs.low_dim.size() == 4);
  CHECK(obs.low_dim.at("robot0_eef_pos").size() == 3);
  CHECK(obs.low_dim.at("robot0_eef_quat").size() == 4);
  CHECK(obs.low_dim.at("robot0_gripper_qpos").size() == 2);
  const auto& object = obs.low_dim.at("object");
  REQUIRE(object.size() == 10);
  const Eigen::Vector3d cube = env.object_pos(), eef = env.eef_pos();
  const Eigen::Quaterniond cq = env.object_quat();
  for (int i = 0; i < 3; ++i) {
    CHECK(object[i] == Approx(cube(i)));
    CHECK(object[7 + i] == Approx(eef(i) - cube(i)));  // gripper_to_cube_pos
  }
  CHECK(object[3] == Approx(cq.x()));
  CHECK(object[6] == Approx(cq.w()));
  // x y z w: the rotation of the quaternion is the end effector's rotation matrix.
  const auto& eq = obs.low_dim.at("robot0_eef_quat");
  const Eigen::Quaterniond from_obs(eq[3], eq[0], eq[1], eq[2]);
  CHECK((from_obs.toRotationMatrix() - env.eef_rot()).norm() < 1e-9);
  const auto& g = obs.low_dim.at("robot0_gripper_qpos");
  CHECK(g[0] == Approx(kFingerOpen));  // open at reset: +0.04 and -0.04 as robosuite's Panda hand
  CHECK(g[1] == Approx(-kFingerOpen));
  CHECK(obs.images.empty());
}

TEST_CASE("manip can: in the target bin with the gripper open / closed / outside", "[manip]") {
  ManipEnv env(options(Task::Can));
  cec::core::Rng rng(4);
  env.reset(rng);
  CHECK_FALSE(env.success());  // it starts in the source bin
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const double rest_z = Layout::kBinFloorTop + Layout::kCanHalfHeight;
  // Gripper open, parked above the target bin, can resting beneath it between the open fingers.
  drive_to(env, {Layout::kBinX, Layout::kTargetBinY, rest_z + 0.01}, -1);
  const Eigen::Vector3d eef = env.eef_pos();
  env.place_object({eef.x(), eef.y(), rest_z}, q);
  CHECK_FALSE(env.gripper_touching_object());
  CHECK(env.success());
  // The same can, fingers closed on it: the gripper has not let go.
  env.set_gripper(1.0 - 2.0 * (Layout::kCanRadius - 0.001) / kFingerOpen);
  CHECK(env.object_grasped());
  CHECK_FALSE(env.success());
  // Released again, but held above the bin: not resting in it.
  env.set_gripper(-1.0);
  CHECK(env.success());
  env.place_object({eef.x(), eef.y(), rest_z + 0.2}, q);
  CHECK_FALSE(env.success());
  // Outside: in the source bin, on the table between the bins, beyond the far wall.
  env.place_object({Layout::kBinX, Layout::kSourceBinY, rest_z}, q);
  CHECK_FALSE(env.success());
  env.place_object({Layout::kBinX, 0.0, Layout::kTableTop + Layout::kCanHalfHeight}, q);
  CHECK_FALSE(env.success());
  env.place_object({Layout::kBinX, Layout::kTargetBinY + 0.2, Layout::kTableTop + Layout::kCanHalfHeight}, q);
  CHECK_FALSE(env.success());
}

TEST_CASE("manip can: object observation is the can pose and its pose in the gripper frame", "[manip]") {
  ManipEnv env(options(Task::Can));
  cec::core::Rng rng(5);
  const ManipObs obs = env.reset(rng);
  const auto& object = obs.low_dim.at("object");
  REQUIRE(object.size() == 14);
  const Eigen::Vector3d can = env.object_pos(), eef = env.eef_pos();
  const Eigen::Matrix3d r = env.eef_rot();
  // Independent check: rotating the relative position back into the world gives can - eef.
  const Eigen::Vector3d rel(object[7], object[8], object[9]);
  CHECK(((r * rel) - (can - eef)).norm() < 1e-9);
  const Eigen::Quaterniond rq(object[13], object[10], object[11], object[12]);
  CHECK(((r * rq.toRotationMatrix()) - env.object_quat().toRotationMatrix()).norm() < 1e-9);
}
