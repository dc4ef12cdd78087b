// MJCF scenes of the manipulation suite, written from primitives: an arm with the Franka Panda's
// kinematics and joint limits, a parallel gripper, the table, each task's objects and the cameras.
#pragma once
#include <array>
#include <string>

namespace cec::envs::manip {

enum class Task { Lift, Can };

// "lift" or "can" (any case); anything else is an input error naming `where`.
Task task_from_name(const std::string& name, const std::string& where = "task");
std::string task_name(Task task);
// robosuite's environment names, written into RoboMimic files' env_args.
std::string robosuite_env_name(Task task);

// Geometry shared by the scene, the success rules and the demonstrators (metres, world frame).
struct Layout {
  static constexpr double kTableTop = 0.8;            // robosuite: table 0.8 m high
  static constexpr double kCubeHalfMin = 0.020;       // Lift cube half-size range
  static constexpr double kCubeHalfMax = 0.022;
  static constexpr double kCubeXYRange = 0.03;        // Lift cube x, y in +-0.03
  // The cube is placed this far above the table and settles in the first physics steps: placed
  // in exact contact, some yawed cubes were thrown by the box-box contact (up to 12 cm).
  static constexpr double kCubeDropClearance = 0.0005;
  static constexpr double kLiftHeight = 0.04;         // success: centre this far above the table
  static constexpr double kCanRadius = 0.033;
  static constexpr double kCanHalfHeight = 0.06;
  static constexpr double kBinX = 0.05;               // both bins' centre x
  static constexpr double kSourceBinY = -0.25;        // the can starts here
  static constexpr double kTargetBinY = 0.25;         // and must end here
  static constexpr double kBinInnerHalf = 0.13;       // inner half-width of a bin (square)
  static constexpr double kBinFloorTop = kTableTop + 0.01;
  static constexpr double kBinWallHeight = 0.07;      // above the bin floor
  static constexpr double kCanSpawnRange = 0.06;      // can centre in +-range around the bin centre
};

// Panda joint limits (rad), from Franka's datasheet, and robosuite's initial arm configuration.
inline constexpr std::array<double, 7> kPandaQMin = {-2.8973, -1.7628, -2.8973, -3.0718,
                                                     -2.8973, -0.0175, -2.8973};
inline constexpr std::array<double, 7> kPandaQMax = {2.8973, 1.7628, 2.8973, -0.0698,
                                                     2.8973, 3.7525, 2.8973};
inline constexpr std::array<double, 7> kPandaTorqueLimit = {87, 87, 87, 87, 12, 12, 12};
inline constexpr double kFingerOpen = 0.04;  // each finger's travel (m): 0.08 m opening

// The initial joint configuration robosuite uses for the Panda.
std::array<double, 7> panda_init_qpos();

// The whole scene of a task as an MJCF document (2 ms physics step, off-screen buffer `offscreen`
// pixels square, which bounds the rendered image size).
std::string scene_xml(Task task, int offscreen = 512);

}  // namespace cec::envs::manip
