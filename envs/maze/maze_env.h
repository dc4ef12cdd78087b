// The maze suite's entry point: options for the four re-created DeepMind Lab tasks (goal_maze,
// obstructed_goal_maze, watermaze, irreversible_path) and the factory that builds one env.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "envs/env.h"

namespace cec::envs::maze {

struct MazeEnvOptions {
  // goal_maze | obstructed_goal_maze | watermaze | irreversible_path
  std::string task = "goal_maze";
  // The paper's difficulty knob in the task's own unit; < 0 selects the task's test value.
  //   goal_maze, obstructed_goal_maze: room count, an integer in [1, 20] (paper 5/10/15 train, 20 test)
  //   watermaze: spawn radius in units, in [0, 700] (paper 150/300/450 train, 580 test)
  //   irreversible_path: built-in difficulty in [0, 1] (paper .1/.3/.5/.7 train, .9 test, 1.0 OOD)
  double difficulty = -1.0;
  // rgb: "rgb" [3, height, width] uint8; symbolic: "symbolic" [C, S, S] uint8 (docs/maze.md);
  // rgb+symbolic: both fields.
  std::string observation = "rgb";
  int height = 72;
  int width = 96;
  int symbolic_size = 9;  // S: side of the ego-centric symbolic grid, odd
  // Episode length limit in agent steps (after action repeat); 0 = task default (docs/maze.md).
  int horizon = 0;
  int action_repeat = 1;        // > 1 wraps the env in ActionRepeat (generalisation probe)
  bool reward_shaping = false;  // wraps in RewardShaping: 5*tanh(r/5), negatives x0.3

  template <class V>
  void fields(V& v) {
    v("task", task);
    v("difficulty", difficulty);
    v("observation", observation);
    v("height", height);
    v("width", width);
    v("symbolic_size", symbolic_size);
    v("horizon", horizon);
    v("action_repeat", action_repeat);
    v("reward_shaping", reward_shaping);
  }
};

// The task names in the order above.
const std::vector<std::string>& task_names();
// The paper's difficulty levels of a task: train levels then the test level (and 1.0 for
// irreversible_path). Throws cec::InputError for an unknown task.
std::vector<double> paper_difficulties(const std::string& task);
// Builds the env (with the wrappers the options ask for). Throws cec::InputError naming the key for
// an unknown task, a difficulty out of range or a bad observation mode; `where` names the source
// of the options in errors (a config file, "cec env render").
std::unique_ptr<Env> make_env(const MazeEnvOptions& options, const std::string& where = "maze env options");

}  // namespace cec::envs::maze
