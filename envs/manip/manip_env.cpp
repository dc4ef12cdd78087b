// The manipulation environment (see manip_env.h): reset placement, control loop, observations in
// RoboMimic's conventions and the success rules of Lift and Can.
#include "envs/manip/manip_env.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "cec/core/error.h"
#include "envs/manip/offscreen_renderer.h"

namespace cec::envs::manip {
namespace {

constexpr double kTimestep = 0.002;
constexpr double kGripperSpeed = 0.01;  // robosuite's Panda gripper: command change per physics step
constexpr double kInitNoise = 0.02;     // robosuite's default joint initialisation noise (rad)

int require_id(const mjModel* m, int type, const char* name) {
  const int id = mj_name2id(m, type, name);
  check(id >= 0, std::string("manip scene: missing element '") + name + "'");
  return id;
}

// MuJoCo quaternion (w x y z) -> RoboMimic's (x y z w).
void push_quat_xyzw(std::vector<double>& v, const Eigen::Quaterniond& q) {
  v.insert(v.end(), {q.x(), q.y(), q.z(), q.w()});
}

}  // namespace

mjModel* load_model_from_xml(const std::string& xml) {
  // mjVFS holds fixed arrays of file names (about 2 MB): keep it off the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "scene.xml";
  check(mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) == 0,
        "load_model_from_xml: could not allocate the virtual file");
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  check(m != nullptr, std::string("load_model_from_xml: MuJoCo rejected the scene: ") + error);
  return m;
}

ManipEnv::ManipEnv(ManipEnvOptions options) : options_(options) {
  if (options_.control_freq <= 0 || 500 % options_.control_freq != 0)
    fail_input("ManipEnvOptions", "control_freq", "a positive divisor of 500 Hz",
               std::to_string(options_.control_freq));
  if (options_.horizon <= 0)
    fail_input("ManipEnvOptions", "horizon", "> 0", std::to_string(options_.horizon));
  if (options_.image_size <= 0 || options_.image_size > 512)
    fail_input("ManipEnvOptions", "image_size", "1..512", std::to_string(options_.image_size));
  xml_ = scene_xml(options_.task);
  model_ = load_model_from_xml(xml_);
  data_ = mj_makeData(model_);
  check(std::abs(model_->opt.timestep - kTimestep) < 1e-12, "manip scene: timestep must be 2 ms");
  substeps_ = static_cast<int>(std::lround(1.0 / (options_.control_freq * kTimestep)));
  site_ = require_id(model_, mjOBJ_SITE, "robot0_grip_site");
  const bool lift = options_.task == Task::Lift;
  object_body_ = require_id(model_, mjOBJ_BODY, lift ? "cube" : "can");
  object_geom_ = require_id(model_, mjOBJ_GEOM, lift ? "cube_geom" : "can_geom");
  const int joint = require_id(model_, mjOBJ_JOINT, lift ? "cube_joint" : "can_joint");
  object_qpos_ = model_->jnt_qposadr[joint];
  object_dof_ = model_->jnt_dofadr[joint];
  finger_l_geom_ = require_id(model_, mjOBJ_GEOM, "robot0_leftfinger_pad");
  finger_r_geom_ = require_id(model_, mjOBJ_GEOM, "robot0_rightfinger_pad");
  finger_l_qpos_ = model_->jnt_qposadr[require_id(model_, mjOBJ_JOINT, "robot0_finger_joint1")];
  finger_r_qpos_ = model_->jnt_qposadr[require_id(model_, mjOBJ_JOINT, "robot0_finger_joint2")];
  osc_ = std::make_unique<OscController>(model_, site_, options_.osc);
  osc_->set_nullspace_target(panda_init_qpos());
  if (options_.cameras) renderer_ = std::make_unique<OffscreenRenderer>(model_);
  core::Rng rng(0);
  reset(rng);
}

ManipEnv::~ManipEnv() {
  renderer_.reset();
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

ManipObs ManipEnv::reset(core::Rng& rng) {
  mj_resetData(model_, data_);
  const auto q0 = panda_init_qpos();
  for (int i = 0; i < 7; ++i)
    data_->qpos[model_->jnt_qposadr[i]] =
        std::clamp(q0[i] + rng.normal(0.0, kInitNoise), kPandaQMin[i], kPandaQMax[i]);
  const double yaw = (2.0 * rng.uniform() - 1.0) * M_PI;
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  if (options_.task == Task::Lift) {
    cube_half_ = Layout::kCubeHalfMin + rng.uniform() * (Layout::kCubeHalfMax - Layout::kCubeHalfMin);
    for (int i = 0; i < 3; ++i) model_->geom_size[3 * object_geom_ + i] = cube_half_;
    model_->geom_rbound[object_geom_] = std::sqrt(3.0) * cube_half_;
    const double x = (2.0 * rng.uniform() - 1.0) * Layout::kCubeXYRange;
    const double y = (2.0 * rng.uniform() - 1.0) * Layout::kCubeXYRange;
    // Dropped from 0.5 mm (Layout::kCubeDropClearance; tests/envs/test_manip_reset.cpp): in exact
    // contact, seed 364 rose 5 mm under a zero action. robosuite drops its objects too.
    place_object({x, y, Layout::kTableTop + cube_half_ + Layout::kCubeDropClearance}, quat);
  } else {
    const double x = Layout::kBinX + (2.0 * rng.uniform() - 1.0) * Layout::kCanSpawnRange;
    const double y = Layout::kSourceBinY + (2.0 * rng.uniform() - 1.0) * Layout::kCanSpawnRange;
    place_object({x, y, Layout::kBinFloorTop + Layout::kCanHalfHeight}, quat);
  }
  set_gripper(-1.0);
  steps_ = 0;
  mj_forward(model_, data_);
  return observe();
}

void ManipEnv::place_object(const Eigen::Vector3d& pos, const Eigen::Quaterniond& quat) {
  double* q = data_->qpos + object_qpos_;
  q[0] = pos.x(), q[1] = pos.y(), q[2] = pos.z();
  q[3] = quat.w(), q[4] = quat.x(), q[5] = quat.y(), q[6] = quat.z();
  for (int i = 0; i < 6; ++i) data_->qvel[object_dof_ + i] = 0.0;
  mj_forward(model_, data_);
}

void ManipEnv::set_gripper(double command) {
  gripper_cmd_ = std::clamp(command, -1.0, 1.0);
  const double open = kFingerOpen * (1.0 - gripper_cmd_) / 2.0;
  data_->qpos[finger_l_qpos_] = open;
  data_->qpos[finger_r_qpos_] = -open;
  apply_gripper_command();
  mj_forward(model_, data_);
}

void ManipEnv::apply_gripper_command() {
  const double open = kFingerOpen * (1.0 - gripper_cmd_) / 2.0;
  data_->ctrl[7] = open;
  data_->ctrl[8] = -open;
}

void ManipEnv::physics_step(const Action& action, bool set_goal) {
  mj_step1(model_, data_);
  if (set_goal) osc_->set_goal(data_, action.data());
  osc_->compute_torques(model_, data_);
  // The gripper command moves toward the action's sign at a fixed rate, as robosuite's Panda hand.
  if (action[6] > 0) gripper_cmd_ = std::min(1.0, gripper_cmd_ + kGripperSpeed);
  if (action[6] < 0) gripper_cmd_ = std::max(-1.0, gripper_cmd_ - kGripperSpeed);
  apply_gripper_command();
  mj_step2(model_, data_);
}

ManipStep ManipEnv::step(const Action& action) {
  Action a;
  for (int i = 0; i < 7; ++i) {
    if (!std::isfinite(action[i]))
      fail_input("ManipEnv::step", "action[" + std::to_string(i) + "]", "a finite number",
                 std::to_string(action[i]));
    a[i] = std::clamp(action[i], -1.0, 1.0);
  }
  for (int s = 0; s < substeps_; ++s) physics_step(a, s == 0);
  mj_forward(model_, data_);
  ++steps_;
  ManipStep out;
  out.success = success();
  out.reward = out.success ? 1.0 : 0.0;
  out.done = out.success || steps_ >= options_.horizon;
  out.obs = observe();
  return out;
}

Eigen::Vector3d ManipEnv::eef_pos() const { return Eigen::Vector3d(data_->site_xpos + 3 * site_); }

Eigen::Matrix3d ManipEnv::eef_rot() const {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = data_->site_xmat[9 * site_ + 3 * i + j];
  return r;
}

Eigen::Vector3d ManipEnv::object_pos() const {
  return Eigen::Vector3d(data_->xpos + 3 * object_body_);
}

Eigen::Quaterniond ManipEnv::object_quat() const {
  const double* q = data_->xquat + 4 * object_body_;
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

Eigen::Vector3d ManipEnv::object_vel() const {
  return Eigen::Vector3d(data_->qvel + object_dof_);
}

double ManipEnv::object_half_size() const {
  return options_.task == Task::Lift ? cube_half_ : Layout::kCanRadius;
}

bool ManipEnv::gripper_touching_object() const {
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    const bool obj = c.geom1 == object_geom_ || c.geom2 == object_geom_;
    const bool finger = c.geom1 == finger_l_geom_ || c.geom2 == finger_l_geom_ ||
                        c.geom1 == finger_r_geom_ || c.geom2 == finger_r_geom_;
    if (obj && finger && c.dist < 0.002) return true;
  }
  return false;
}

bool ManipEnv::object_grasped() const {
  bool left = false, right = false;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    if (c.geom1 != object_geom_ && c.geom2 != object_geom_) continue;
    if (c.dist > 0.002) continue;
    left |= c.geom1 == finger_l_geom_ || c.geom2 == finger_l_geom_;
    right |= c.geom1 == finger_r_geom_ || c.geom2 == finger_r_geom_;
  }
  return left && right;
}

bool ManipEnv::success() const {
  const Eigen::Vector3d p = object_pos();
  if (options_.task == Task::Lift) return p.z() > Layout::kTableTop + Layout::kLiftHeight;
  // Can: centre over the target bin's floor, resting low in the bin, and the gripper let go.
  const double inner = Layout::kBinInnerHalf;
  const bool in_bin = std::abs(p.x() - Layout::kBinX) < inner &&
                      std::abs(p.y() - Layout::kTargetBinY) < inner &&
                      p.z() > Layout::kBinFloorTop && p.z() < Layout::kBinFloorTop + 0.1;
  return in_bin && object_vel().head<3>().norm() < 0.05 && !gripper_touching_object();
}

ManipObs ManipEnv::observe() {
  ManipObs obs;
  const Eigen::Vector3d eef = eef_pos();
  const Eigen::Quaterniond eef_q(eef_rot());
  obs.low_dim["robot0_eef_pos"] = {eef.x(), eef.y(), eef.z()};
  push_quat_xyzw(obs.low_dim["robot0_eef_quat"], eef_q);
  obs.low_dim["robot0_gripper_qpos"] = {data_->qpos[finger_l_qpos_], data_->qpos[finger_r_qpos_]};
  const Eigen::Vector3d p = object_pos();
  const Eigen::Quaterniond q = object_quat();
  std::vector<double>& object = obs.low_dim["object"];
  object = {p.x(), p.y(), p.z()};
  push_quat_xyzw(object, q);
  if (options_.task == Task::Lift) {
    const Eigen::Vector3d rel = eef - p;  // robosuite's gripper_to_cube_pos
    object.insert(object.end(), {rel.x(), rel.y(), rel.z()});
  } else {
    // robosuite's Can_to_robot0_eef_pos / _quat: the can's pose in the end-effector frame.
    const Eigen::Matrix3d r = eef_rot();
    const Eigen::Vector3d rel = r.transpose() * (p - eef);
    const Eigen::Quaterniond rel_q(r.transpose() * q.toRotationMatrix());
    object.insert(object.end(), {rel.x(), rel.y(), rel.z()});
    push_quat_xyzw(object, rel_q);
  }
  if (renderer_) {
    const int n = options_.image_size;
    obs.image_size = n;
    for (const auto& cam : kCameras) {
      auto& img = obs.images[cam + "_image"];
      img.resize(static_cast<size_t>(n) * n * 3);
      renderer_->render(model_, data_, cam, n, n, img.data());
    }
  }
  return obs;
}

std::vector<uint8_t> ManipEnv::render(const std::string& camera, int width, int height) {
  if (!renderer_) renderer_ = std::make_unique<OffscreenRenderer>(model_);
  return renderer_->render(model_, data_, camera, width, height);
}

int ManipEnv::state_size() const { return 1 + model_->nq + model_->nv; }

std::vector<double> ManipEnv::state() const {
  std::vector<double> s;
  s.reserve(state_size());
  s.push_back(data_->time);
  s.insert(s.end(), data_->qpos, data_->qpos + model_->nq);
  s.insert(s.end(), data_->qvel, data_->qvel + model_->nv);
  return s;
}

void ManipEnv::set_state(const std::vector<double>& state) {
  if (static_cast<int>(state.size()) != state_size())
    fail_input("ManipEnv::set_state", "state", std::to_string(state_size()) + " values",
               std::to_string(state.size()));
  for (size_t i = 0; i < state.size(); ++i)
    if (!std::isfinite(state[i]))
      fail_input("ManipEnv::set_state", "state[" + std::to_string(i) + "]", "a finite number",
                 std::to_string(state[i]));
  data_->time = state[0];
  std::copy(state.begin() + 1, state.begin() + 1 + model_->nq, data_->qpos);
  std::copy(state.begin() + 1 + model_->nq, state.end(), data_->qvel);
  // The gripper command is not part of robosuite's state; recover it from the finger opening.
  const double open = (data_->qpos[finger_l_qpos_] - data_->qpos[finger_r_qpos_]) / 2.0;
  gripper_cmd_ = std::clamp(1.0 - 2.0 * open / kFingerOpen, -1.0, 1.0);
  apply_gripper_command();
  mj_forward(model_, data_);
}

}  // namespace cec::envs::manip
