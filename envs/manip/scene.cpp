// MJCF scenes of the manipulation suite (see scene.h). The arm follows the Panda's modified DH
// parameters: each link body is placed by RotX(alpha_{i-1}) TransX(a_{i-1}) TransZ(d_i).
#include "envs/manip/scene.h"

#include <cctype>
#include <cmath>
#include <sstream>

#include "cec/core/error.h"

namespace cec::envs::manip {
namespace {

struct Vec3 {
  double x, y, z;
};

std::string v3(Vec3 v) {
  std::ostringstream s;
  s.precision(12);
  s << v.x << " " << v.y << " " << v.z;
  return s.str();
}

// Panda modified DH rows (a_{i-1}, d_i, alpha_{i-1}) for joints 1..7 and the flange.
struct DhRow {
  double a, d, alpha;
};
constexpr DhRow kDh[8] = {{0, 0.333, 0},          {0, 0, -M_PI / 2},    {0, 0.316, M_PI / 2},
                          {0.0825, 0, M_PI / 2},  {-0.0825, 0.384, -M_PI / 2},
                          {0, 0, M_PI / 2},       {0.088, 0, M_PI / 2}, {0, 0.107, 0}};

Vec3 dh_pos(const DhRow& r) { return {r.a, -r.d * std::sin(r.alpha), r.d * std::cos(r.alpha)}; }
std::string dh_quat(const DhRow& r) {
  std::ostringstream s;
  s.precision(12);
  s << std::cos(r.alpha / 2) << " " << std::sin(r.alpha / 2) << " 0 0";
  return s.str();
}

std::string capsule(Vec3 from, Vec3 to, double radius, const char* rgba) {
  std::ostringstream s;
  s.precision(12);
  s << "<geom type=\"capsule\" fromto=\"" << v3(from) << " " << v3(to) << "\" size=\"" << radius
    << "\" rgba=\"" << rgba << "\" contype=\"0\" conaffinity=\"0\" group=\"1\"/>\n";
  return s.str();
}

// Visual skeleton of link i (1-based) in its own frame: capsules along the segments to the child.
std::string link_geoms(int i) {
  const char* white = "0.92 0.92 0.95 1";
  const char* dark = "0.25 0.25 0.28 1";
  switch (i) {
    case 1: return capsule({0, 0, -0.19}, {0, 0, 0}, 0.06, white);
    case 2: return capsule({0, 0, 0}, {0, -0.19, 0}, 0.06, white);
    case 3:
      return capsule({0, 0, -0.13}, {0, 0, 0}, 0.055, white) +
             capsule({0, 0, 0}, {0.0825, 0, 0}, 0.05, dark);
    case 4:
      return capsule({0, 0, 0}, {-0.0825, 0.08, 0}, 0.05, white) +
             capsule({-0.0825, 0.08, 0}, {-0.0825, 0.3, 0}, 0.045, white);
    case 5: return capsule({0, 0, -0.04}, {0, 0, 0.04}, 0.045, dark);
    case 6: return capsule({0, 0, 0}, {0.088, 0, 0}, 0.045, white);
    default: return capsule({0, 0, -0.03}, {0, 0, 0.07}, 0.04, dark);
  }
}

std::string box(const std::string& name, Vec3 pos, Vec3 half, const char* rgba,
                const std::string& extra = "") {
  std::ostringstream s;
  s.precision(12);
  s << "<geom";
  if (!name.empty()) s << " name=\"" << name << "\"";
  s << " type=\"box\" pos=\"" << v3(pos) << "\" size=\"" << v3(half) << "\" rgba=\"" << rgba
    << "\" " << extra << "/>\n";
  return s.str();
}

// The arm, hand, fingers and wrist camera, based at `base`.
std::string robot_xml(Vec3 base) {
  std::ostringstream s;
  s.precision(12);
  s << "<body name=\"robot0_base\" pos=\"" << v3(base) << "\">\n";
  // Pedestal down to the floor and the link-0 housing.
  s << box("", {0, 0, -base.z / 2}, {0.1, 0.1, base.z / 2}, "0.3 0.3 0.32 1",
           "contype=\"0\" conaffinity=\"0\" group=\"1\"");
  s << "<geom type=\"cylinder\" pos=\"0 0 0.07\" size=\"0.07 0.07\" rgba=\"0.92 0.92 0.95 1\" "
       "contype=\"0\" conaffinity=\"0\" group=\"1\"/>\n";
  for (int i = 0; i < 7; ++i) {
    s << "<body name=\"robot0_link" << i + 1 << "\" pos=\"" << v3(dh_pos(kDh[i])) << "\" quat=\""
      << dh_quat(kDh[i]) << "\">\n";
    s << "<joint name=\"robot0_joint" << i + 1 << "\" type=\"hinge\" axis=\"0 0 1\" range=\""
      << kPandaQMin[i] << " " << kPandaQMax[i] << "\" limited=\"true\" damping=\"0.1\" "
      << "armature=\"0.1\"/>\n";
    s << link_geoms(i + 1);
  }
  // The hand sits on the flange rotated by -45 degrees about its axis, as on the real Panda.
  s << "<body name=\"robot0_hand\" pos=\"" << v3(dh_pos(kDh[7])) << "\" quat=\""
    << std::cos(-M_PI / 8) << " 0 0 " << std::sin(-M_PI / 8) << "\">\n";
  s << box("robot0_hand_geom", {0, 0, 0.03}, {0.02, 0.095, 0.025}, "0.92 0.92 0.95 1",
           "contype=\"2\" conaffinity=\"1\" mass=\"0.6\"");
  s << "<site name=\"robot0_grip_site\" pos=\"0 0 0.1034\" size=\"0.005\" rgba=\"1 0 0 0\"/>\n";
  s << "<camera name=\"robot0_eye_in_hand\" pos=\"0.06 0 0.02\" quat=\"0 0.707107 0.707107 0\" "
       "fovy=\"75\"/>\n";
  const char* finger = "friction=\"1.5 0.01 0.0001\" contype=\"2\" conaffinity=\"1\" mass=\"0.05\" "
                       "condim=\"4\"";
  s << "<body name=\"robot0_leftfinger\" pos=\"0 0 0.0584\">\n"
    << "<joint name=\"robot0_finger_joint1\" type=\"slide\" axis=\"0 1 0\" range=\"0 "
    << kFingerOpen << "\" limited=\"true\" damping=\"5\" armature=\"0.01\"/>\n"
    << box("robot0_leftfinger_pad", {0, 0.008, 0.03}, {0.009, 0.008, 0.035}, "0.3 0.3 0.32 1",
           finger)
    << "</body>\n";
  s << "<body name=\"robot0_rightfinger\" pos=\"0 0 0.0584\">\n"
    << "<joint name=\"robot0_finger_joint2\" type=\"slide\" axis=\"0 1 0\" range=\"" << -kFingerOpen
    << " 0\" limited=\"true\" damping=\"5\" armature=\"0.01\"/>\n"
    << box("robot0_rightfinger_pad", {0, -0.008, 0.03}, {0.009, 0.008, 0.035}, "0.3 0.3 0.32 1",
           finger)
    << "</body>\n";
  s << "</body>\n";                                // hand
  for (int i = 0; i < 7; ++i) s << "</body>\n";  // links
  s << "</body>\n";                                // base
  return s.str();
}

std::string table_xml(Vec3 half) {
  const double top = Layout::kTableTop;
  std::ostringstream s;
  s.precision(12);
  s << box("table_top", {0, 0, top - half.z}, half, "0.55 0.42 0.3 1",
           "friction=\"1 0.005 0.0001\"");
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      s << box("", {sx * (half.x - 0.03), sy * (half.y - 0.03), (top - 2 * half.z) / 2},
               {0.02, 0.02, (top - 2 * half.z) / 2}, "0.4 0.3 0.2 1",
               "contype=\"0\" conaffinity=\"0\" group=\"1\"");
  return s.str();
}

std::string bin_xml(const std::string& name, double y, const char* rgba) {
  const double x = Layout::kBinX, h = Layout::kBinInnerHalf, t = 0.005;
  const double floor_z = Layout::kBinFloorTop - t, wall_h = Layout::kBinWallHeight / 2;
  const double wall_z = Layout::kBinFloorTop + wall_h;
  std::ostringstream s;
  s.precision(12);
  s << box(name + "_floor", {x, y, floor_z}, {h + 2 * t, h + 2 * t, t}, rgba);
  s << box(name + "_wall_xn", {x - h - t, y, wall_z}, {t, h + 2 * t, wall_h}, rgba);
  s << box(name + "_wall_xp", {x + h + t, y, wall_z}, {t, h + 2 * t, wall_h}, rgba);
  s << box(name + "_wall_yn", {x, y - h - t, wall_z}, {h, t, wall_h}, rgba);
  s << box(name + "_wall_yp", {x, y + h + t, wall_z}, {h, t, wall_h}, rgba);
  return s.str();
}

}  // namespace

Task task_from_name(const std::string& name, const std::string& where) {
  std::string lower;
  for (char c : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "lift") return Task::Lift;
  if (lower == "can") return Task::Can;
  fail_input(where, "task", "one of lift, can", "'" + name + "'");
}

std::string task_name(Task task) { return task == Task::Lift ? "lift" : "can"; }

std::string robosuite_env_name(Task task) { return task == Task::Lift ? "Lift" : "PickPlaceCan"; }

std::array<double, 7> panda_init_qpos() {
  return {0.0, M_PI / 16.0, 0.0, -M_PI / 2.0 - M_PI / 3.0, 0.0, M_PI - 0.2, M_PI / 4};
}

std::string scene_xml(Task task, int offscreen) {
  std::ostringstream s;
  s.precision(12);
  s << "<mujoco model=\"cec_" << task_name(task) << "\">\n"
    << "<compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n"
    << "<option timestep=\"0.002\" cone=\"elliptic\" impratio=\"5\"/>\n"
    << "<visual><global offwidth=\"" << offscreen << "\" offheight=\"" << offscreen
    << "\"/><quality shadowsize=\"1024\"/><headlight ambient=\"0.35 0.35 0.35\" "
       "diffuse=\"0.5 0.5 0.5\"/></visual>\n"
    << "<asset><texture name=\"floor_tex\" type=\"2d\" builtin=\"checker\" rgb1=\"0.25 0.27 0.3\" "
       "rgb2=\"0.18 0.2 0.22\" width=\"256\" height=\"256\"/>"
       "<material name=\"floor_mat\" texture=\"floor_tex\" texrepeat=\"8 8\"/></asset>\n"
    << "<worldbody>\n"
    << "<light directional=\"true\" pos=\"0 0 4\" dir=\"0.2 0.1 -1\" diffuse=\"0.6 0.6 0.6\"/>\n"
    << "<geom name=\"floor\" type=\"plane\" size=\"3 3 0.1\" material=\"floor_mat\"/>\n"
    // robosuite's agentview camera: in front of the table looking back at the robot, 45 deg down.
    << "<camera name=\"agentview\" pos=\"0.5 0 1.35\" quat=\"0.653 0.271 0.271 0.653\" "
       "fovy=\"45\"/>\n";
  if (task == Task::Lift) {
    s << table_xml({0.4, 0.4, 0.025});
    s << robot_xml({-0.56, 0, 0.912});
    s << "<body name=\"cube\" pos=\"0 0 " << Layout::kTableTop + Layout::kCubeHalfMax << "\">\n"
      << "<freejoint name=\"cube_joint\"/>\n"
      << box("cube_geom", {0, 0, 0},
             {Layout::kCubeHalfMax, Layout::kCubeHalfMax, Layout::kCubeHalfMax}, "0.85 0.1 0.1 1",
             "friction=\"1 0.005 0.0001\" condim=\"4\" density=\"1000\"")
      << "</body>\n";
  } else {
    s << table_xml({0.35, 0.45, 0.025});
    s << robot_xml({-0.5, 0, 0.912});
    s << bin_xml("bin1", Layout::kSourceBinY, "0.45 0.35 0.25 1");
    s << bin_xml("bin2", Layout::kTargetBinY, "0.3 0.45 0.3 1");
    s << "<body name=\"can\" pos=\"" << Layout::kBinX << " " << Layout::kSourceBinY << " "
      << Layout::kBinFloorTop + Layout::kCanHalfHeight << "\">\n"
      << "<freejoint name=\"can_joint\"/>\n"
      << "<geom name=\"can_geom\" type=\"cylinder\" size=\"" << Layout::kCanRadius << " "
      << Layout::kCanHalfHeight
      << "\" rgba=\"0.75 0.75 0.8 1\" friction=\"1 0.005 0.0001\" condim=\"4\" mass=\"0.15\"/>\n"
      << "<geom type=\"cylinder\" pos=\"0 0 0\" size=\"" << Layout::kCanRadius + 0.0005 << " "
      << Layout::kCanHalfHeight * 0.5
      << "\" rgba=\"0.8 0.15 0.15 1\" contype=\"0\" conaffinity=\"0\" mass=\"0.0001\"/>\n"
      << "</body>\n";
  }
  s << "</worldbody>\n<actuator>\n";
  for (int i = 0; i < 7; ++i)
    s << "<motor name=\"robot0_torq_j" << i + 1 << "\" joint=\"robot0_joint" << i + 1
      << "\" ctrllimited=\"true\" ctrlrange=\"" << -kPandaTorqueLimit[i] << " "
      << kPandaTorqueLimit[i] << "\"/>\n";
  s << "<position name=\"robot0_gripper_l\" joint=\"robot0_finger_joint1\" kp=\"1000\" "
       "ctrllimited=\"true\" ctrlrange=\"0 "
    << kFingerOpen << "\" forcelimited=\"true\" forcerange=\"-20 20\"/>\n"
    << "<position name=\"robot0_gripper_r\" joint=\"robot0_finger_joint2\" kp=\"1000\" "
       "ctrllimited=\"true\" ctrlrange=\""
    << -kFingerOpen << " 0\" forcelimited=\"true\" forcerange=\"-20 20\"/>\n"
    << "</actuator>\n</mujoco>\n";
  return s.str();
}

}  // namespace cec::envs::manip
