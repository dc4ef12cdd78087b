// Operational-space pose controller (see osc_controller.h). Position and orientation are
// decoupled as in robosuite's default: each gets its own task-space inertia.
#include "envs/manip/osc_controller.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "cec/core/error.h"

namespace cec::envs::manip {
namespace {

using Mat7 = Eigen::Matrix<double, 7, 7>;
using Mat37 = Eigen::Matrix<double, 3, 7>;
using Vec7 = Eigen::Matrix<double, 7, 1>;

Eigen::Matrix3d site_rot(const mjData* d, int site) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = d->site_xmat[9 * site + 3 * i + j];
  return r;
}

// Pseudo-inverse of a small symmetric positive semi-definite matrix: near-singular directions
// (arm at a singularity) get no force rather than an unbounded one.
template <int N>
Eigen::Matrix<double, N, N> spd_pinv(const Eigen::Matrix<double, N, N>& a) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> es(a);
  Eigen::Matrix<double, N, 1> inv = es.eigenvalues();
  for (int i = 0; i < N; ++i) inv(i) = inv(i) > 1e-6 ? 1.0 / inv(i) : 0.0;
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

Eigen::Vector3d orientation_error(const Eigen::Matrix3d& desired, const Eigen::Matrix3d& current) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) e += current.col(i).cross(desired.col(i));
  return 0.5 * e;
}

Eigen::Matrix3d axis_angle_to_matrix(const Eigen::Vector3d& aa) {
  const double angle = aa.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, aa / angle).toRotationMatrix();
}

Eigen::Vector3d matrix_to_axis_angle(const Eigen::Matrix3d& r) {
  Eigen::AngleAxisd aa(r);
  return aa.axis() * aa.angle();
}

OscController::OscController(const mjModel* m, int site, OscOptions options)
    : site_(site), options_(options) {
  check(m->nv >= 7 && m->nu >= 7, "OscController: the model needs 7 arm dofs and motors first");
  check(site >= 0 && site < m->nsite, "OscController: end-effector site out of range");
  for (int i = 0; i < 7; ++i) {
    torque_lo_[i] = m->actuator_ctrlrange[2 * i];
    torque_hi_[i] = m->actuator_ctrlrange[2 * i + 1];
  }
}

void OscController::set_goal(const mjData* d, const double* delta6) {
  Eigen::Vector3d dp, dr;
  for (int i = 0; i < 3; ++i) {
    dp(i) = std::clamp(delta6[i], -1.0, 1.0) * options_.pos_scale;
    dr(i) = std::clamp(delta6[3 + i], -1.0, 1.0) * options_.ori_scale;
  }
  goal_pos_ = Eigen::Vector3d(d->site_xpos + 3 * site_) + dp;
  goal_rot_ = axis_angle_to_matrix(dr) * site_rot(d, site_);
}

void OscController::compute_torques(const mjModel* m, mjData* d) {
  const int nv = m->nv;
  jacp_.resize(3 * nv);
  jacr_.resize(3 * nv);
  full_m_.resize(nv * nv);
  auto& jacp = jacp_;
  auto& jacr = jacr_;
  auto& full_m = full_m_;
  mj_jacSite(m, d, jacp.data(), jacr.data(), site_);
  mj_fullM(m, full_m.data(), d->qM);
  Mat37 jp, jr;
  Mat7 mass;
  Vec7 qd, q;
  for (int i = 0; i < 7; ++i) {
    for (int r = 0; r < 3; ++r) {
      jp(r, i) = jacp[r * nv + i];
      jr(r, i) = jacr[r * nv + i];
    }
    for (int j = 0; j < 7; ++j) mass(i, j) = full_m[i * nv + j];
    qd(i) = d->qvel[m->jnt_dofadr[i]];
    q(i) = d->qpos[m->jnt_qposadr[i]];
  }
  const Mat7 mass_inv = mass.inverse();
  const double kp = options_.kp, kd = 2.0 * std::sqrt(kp) * options_.damping_ratio;
  const Eigen::Vector3d pos_err = goal_pos_ - Eigen::Vector3d(d->site_xpos + 3 * site_);
  const Eigen::Vector3d ori_err = orientation_error(goal_rot_, site_rot(d, site_));
  const Eigen::Vector3d lin_vel = jp * qd, ang_vel = jr * qd;

  const Eigen::Matrix3d lambda_pos = spd_pinv<3>(jp * mass_inv * jp.transpose());
  const Eigen::Matrix3d lambda_ori = spd_pinv<3>(jr * mass_inv * jr.transpose());
  const Eigen::Vector3d force = lambda_pos * (kp * pos_err - kd * lin_vel);
  const Eigen::Vector3d torque = lambda_ori * (kp * ori_err - kd * ang_vel);

  Eigen::Matrix<double, 6, 7> j;
  j << jp, jr;
  const Eigen::Matrix<double, 6, 6> lambda = spd_pinv<6>(j * mass_inv * j.transpose());
  const Eigen::Matrix<double, 7, 6> j_bar = mass_inv * j.transpose() * lambda;
  const double kd_null = 2.0 * std::sqrt(options_.kp_null);
  Vec7 q_err;
  for (int i = 0; i < 7; ++i) q_err(i) = q_null_[i] - q(i);
  const Vec7 null_torque = mass * (options_.kp_null * q_err - kd_null * qd);
  const Vec7 tau = jp.transpose() * force + jr.transpose() * torque +
                   (Mat7::Identity() - j.transpose() * j_bar.transpose()) * null_torque;
  for (int i = 0; i < 7; ++i)
    d->ctrl[i] = std::clamp(tau(i) + d->qfrc_bias[m->jnt_dofadr[i]], torque_lo_[i], torque_hi_[i]);
}

}  // namespace cec::envs::manip
