// The manipulation arm: Panda forward kinematics against the DH table computed independently, and
// the operational-space controller reaching commanded poses.
#include <catch2/catch.hpp>

#include "cec/core/error.h"

#include <cmath>

#include "envs/manip/manip_env.h"

using namespace cec::envs::manip;

namespace {

// Modified-DH transform RotX(alpha) TransX(a) RotZ(theta) TransZ(d), as in Franka's documentation.
Eigen::Matrix4d dh(double a, double d, double alpha, double theta) {
  Eigen::Matrix4d rx = Eigen::Matrix4d::Identity(), tx = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d rz = Eigen::Matrix4d::Identity(), tz = Eigen::Matrix4d::Identity();
  rx.block<3, 3>(0, 0) = Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()).toRotationMatrix();
  rz.block<3, 3>(0, 0) = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  tx(0, 3) = a;
  tz(2, 3) = d;
  return rx * tx * rz * tz;
}

// Flange pose of the Panda relative to its base, then the hand (rotated -45 deg) and TCP 0.1034 m.
Eigen::Matrix4d panda_tcp(const double* q) {
  const double a[8] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0};
  const double d[8] = {0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107};
  const double al[8] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2, 0};
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 8; ++i) t = t * dh(a[i], d[i], al[i], i < 7 ? q[i] : -M_PI / 4);
  Eigen::Matrix4d tcp = Eigen::Matrix4d::Identity();
  tcp(2, 3) = 0.1034;
  return t * tcp;
}

Action toward(const ManipEnv& env, const Eigen::Vector3d& p, const Eigen::Matrix3d& r) {
  const Eigen::Vector3d e = (p - env.eef_pos()) / 0.05;
  const Eigen::Vector3d w = matrix_to_axis_angle(r * env.eef_rot().transpose()) / 0.5;
  Action a{};
  for (int i = 0; i < 3; ++i) a[i] = e(i), a[3 + i] = w(i);
  a[6] = -1;
  return a;
}

}  // namespace

TEST_CASE("manip arm: forward kinematics match the Panda DH table", "[manip]") {
  ManipEnv env{ManipEnvOptions{}};
  cec::core::Rng rng(3);
  const int base = mj_name2id(env.model(), mjOBJ_BODY, "robot0_base");
  for (int trial = 0; trial < 5; ++trial) {
    env.reset(rng);
    double q[7];
    for (int i = 0; i < 7; ++i) {
      q[i] = kPandaQMin[i] + rng.uniform() * (kPandaQMax[i] - kPandaQMin[i]);
      env.data()->qpos[i] = q[i];
    }
    mj_forward(env.model(), env.data());
    const Eigen::Matrix4d t = panda_tcp(q);
    const Eigen::Vector3d base_pos(env.data()->xpos + 3 * base);
    const Eigen::Vector3d expect = base_pos + t.block<3, 1>(0, 3);
    CHECK((env.eef_pos() - expect).norm() < 1e-9);
    CHECK((env.eef_rot() - t.block<3, 3>(0, 0)).norm() < 1e-9);
  }
  for (int i = 0; i < 7; ++i) {
    const int j = mj_name2id(env.model(), mjOBJ_JOINT, ("robot0_joint" + std::to_string(i + 1)).c_str());
    CHECK(env.model()->jnt_range[2 * j] == Approx(kPandaQMin[i]));
    CHECK(env.model()->jnt_range[2 * j + 1] == Approx(kPandaQMax[i]));
  }
}

TEST_CASE("manip controller: an action sets the goal at the scaled delta", "[manip]") {
  ManipEnv env{ManipEnvOptions{}};
  cec::core::Rng rng(5);
  env.reset(rng);
  const Eigen::Vector3d p = env.eef_pos();
  const Eigen::Matrix3d r = env.eef_rot();
  const double delta[6] = {1.0, -0.5, 2.0, 0.0, 0.0, -1.0};  // 2.0 is clipped to 1
  env.controller().set_goal(env.data(), delta);
  const Eigen::Vector3d dp = env.controller().goal_pos() - p;
  CHECK(dp.x() == Approx(0.05));
  CHECK(dp.y() == Approx(-0.025));
  CHECK(dp.z() == Approx(0.05));
  const Eigen::Vector3d rot = matrix_to_axis_angle(env.controller().goal_rot() * r.transpose());
  CHECK(rot.z() == Approx(-0.5));
  CHECK(std::abs(rot.x()) < 1e-9);
}

TEST_CASE("manip controller: brings the end effector to a target pose", "[manip]") {
  ManipEnv env{ManipEnvOptions{}};
  cec::core::Rng rng(7);
  const Eigen::Vector3d offsets[3] = {{0.12, 0.1, -0.12}, {-0.05, -0.15, 0.05}, {0.1, 0, -0.15}};
  const double yaws[3] = {0.6, -0.4, 1.0};
  for (int k = 0; k < 3; ++k) {
    env.reset(rng);
    const Eigen::Vector3d target = env.eef_pos() + offsets[k];
    const Eigen::Matrix3d rt =
        Eigen::AngleAxisd(yaws[k], Eigen::Vector3d::UnitZ()).toRotationMatrix() * env.eef_rot();
    for (int t = 0; t < 60; ++t) env.step(toward(env, target, rt));
    CHECK((env.eef_pos() - target).norm() < 0.005);
    CHECK(Eigen::AngleAxisd(rt * env.eef_rot().transpose()).angle() < 0.02);
  }
}

TEST_CASE("manip controller: a zero action holds the pose against gravity", "[manip]") {
  ManipEnv env{ManipEnvOptions{}};
  cec::core::Rng rng(9);
  env.reset(rng);
  for (int t = 0; t < 5; ++t) env.step({0, 0, 0, 0, 0, 0, -1});
  const Eigen::Vector3d p = env.eef_pos();
  for (int t = 0; t < 20; ++t) env.step({0, 0, 0, 0, 0, 0, -1});
  CHECK((env.eef_pos() - p).norm() < 0.003);
}

TEST_CASE("manip env: bad actions and states are input errors", "[manip]") {
  ManipEnv env{ManipEnvOptions{}};
  const Action nan_action = {0, 0, NAN, 0, 0, 0, 0};
  CHECK_THROWS_AS(env.step(nan_action), cec::InputError);
  const std::vector<double> short_state = {1.0, 2.0};
  CHECK_THROWS_AS(env.set_state(short_state), cec::InputError);
  ManipEnvOptions bad;
  bad.control_freq = 7;
  CHECK_THROWS_AS(ManipEnv{bad}, cec::InputError);
}

TEST_CASE("manip env: state() and set_state() round-trip and replay deterministically", "[manip]") {
  ManipEnv env{ManipEnvOptions{}};
  cec::core::Rng rng(11);
  env.reset(rng);
  for (int t = 0; t < 3; ++t) env.step({0.5, 0, -0.5, 0, 0, 0.2, -1});
  const std::vector<double> s = env.state();
  CHECK(static_cast<int>(s.size()) == 1 + env.model()->nq + env.model()->nv);
  env.step({0.3, 0.3, 0, 0, 0, 0, -1});
  const std::vector<double> after = env.state();
  env.set_state(s);
  CHECK(env.state() == s);
  env.step({0.3, 0.3, 0, 0, 0, 0, -1});
  const std::vector<double> again = env.state();
  for (size_t i = 0; i < after.size(); ++i) CHECK(again[i] == Approx(after[i]).margin(1e-6));
}
