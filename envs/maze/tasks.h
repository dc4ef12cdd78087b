// The four tasks: their difficulty knobs and ranges, horizons, rewards and action sets, and the
// per-episode world each one draws from a seed.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "envs/maze/world.h"

namespace cec::envs::maze {

enum class TaskKind { kGoalMaze, kObstructedGoalMaze, kWatermaze, kIrreversiblePath };

struct ActionSet {
  std::vector<std::string> names;
  std::vector<Motion> motions;
};

struct TaskDef {
  TaskKind kind;
  std::string name;
  std::string knob;              // what the difficulty means
  double min_difficulty, max_difficulty;
  bool integer_difficulty;
  double test_difficulty;        // the paper's test level (the default)
  std::vector<double> paper_levels;  // train levels, test level (and OOD)
  int horizon;                   // default episode length in agent steps
  double goal_reward;
};

const std::vector<TaskDef>& task_defs();
// Throws cec::InputError(where, "task", ...) listing the valid task names.
const TaskDef& find_task(const std::string& name, const std::string& where);
// Throws cec::InputError(where, "difficulty", ...) naming the knob and range.
void check_difficulty(const TaskDef& task, double difficulty, const std::string& where);

// Motion per step: forward/strafe speeds in cells (1 cell = 100 units), turns in degrees.
inline constexpr double kMoveSpeed = 0.3;
inline constexpr double kStrafeSpeed = 0.2;
inline constexpr double kLookSmallDeg = 15.0;
inline constexpr double kLookLargeDeg = 45.0;
inline constexpr double kLookVerticalDeg = 10.0;
// 7 actions (goal maze, obstructed goal maze, irreversible path) or 15 (watermaze).
const ActionSet& action_set(TaskKind kind);

// A fresh episode of `task` at `difficulty`, drawn from `seed` alone.
World make_world(const TaskDef& task, double difficulty, uint64_t seed);

// Region colours: a fixed list of well-separated colours (none close to the goal's gold).
std::array<Rgb, 64> base_palette();

}  // namespace cec::envs::maze
