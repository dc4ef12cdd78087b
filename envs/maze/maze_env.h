// The maze suite's entry point: options for the four re-created DeepMind Lab tasks (goal_maze,
// obstructed_goal_maze, watermaze, irreversible_path) and the factory that builds one env.
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cec/core/enum_names.h"

#include "envs/env.h"
#include "envs/maze/renderer.h"
#include "envs/maze/tasks.h"
#include "envs/maze/world.h"

namespace cec::envs::maze {

// What the symbolic grid shows (MazeEnvOptions::symbolic_view).
enum class SymbolicView { kSeeThrough, kOccluded };

// The fields an env gives (MazeEnvOptions::observation): rgb | symbolic | rgb+symbolic.
enum class ObservationMode { kRgb, kSymbolic, kRgbSymbolic };
inline bool has_rgb(ObservationMode m) { return m != ObservationMode::kSymbolic; }
inline bool has_symbolic(ObservationMode m) { return m != ObservationMode::kRgb; }

struct MazeEnvOptions {
  // goal_maze | obstructed_goal_maze | watermaze | irreversible_path
  std::string task = "goal_maze";
  // The paper's difficulty knob in the task's own unit; < 0 selects the task's test value.
  //   goal_maze, obstructed_goal_maze: room count, an integer in [1, 20] (paper 5/10/15 train, 20 test)
  //   watermaze: spawn radius in units, in [0, 600] (paper 150/300/450 train, 580 test)
  //   irreversible_path: built-in difficulty in [0, 1] (paper .1/.3/.5/.7 train, .9 test, 1.0 OOD)
  double difficulty = -1.0;
  // rgb: "rgb" [3, height, width] uint8; symbolic: "symbolic" [C, S, S] uint8 (docs/maze.md);
  // rgb+symbolic: both fields.
  ObservationMode observation = ObservationMode::kRgb;
  int height = 72;
  int width = 96;
  int symbolic_size = 9;  // S: side of the ego-centric symbolic grid, odd
  // see_through: the symbolic grid shows every cell of its window (walls do not hide what is
  // behind them); occluded: only the cells the ego camera (height x width, 90 degree field of
  // view) sees from the pose, the others kUnseen (envs/maze/renderer.h, docs/maze.md).
  SymbolicView symbolic_view = SymbolicView::kSeeThrough;
  // Episode length limit in agent steps (after action repeat); 0 = task default (docs/maze.md).
  int horizon = 0;
  int action_repeat = 1;        // > 1 wraps the env in ActionRepeat (generalisation probe)
  bool reward_shaping = false;  // wraps in RewardShaping: 5*tanh(r/5), negatives x0.3
  // How many episodes share one world (maze, goal and spawn pose, as drawn from the seed of the
  // first of them): 1 = a fresh world every episode (the tasks as defined); n > 1 = the env keeps
  // the world it drew for n resets, then draws again; 0 = it keeps it for its whole life. A new
  // difficulty always draws a new world. The positive control of cross-episodic memory (an
  // evaluation run's episodes share one maze: docs/science.md).
  int world_episodes = 1;

  template <class V>
  void fields(V& v) {
    v("task", task);
    v("difficulty", difficulty);
    v("observation", observation);
    v("height", height);
    v("width", width);
    v("symbolic_size", symbolic_size);
    v("symbolic_view", symbolic_view);
    v("horizon", horizon);
    v("action_repeat", action_repeat);
    v("reward_shaping", reward_shaping);
    v("world_episodes", world_episodes);
  }
};

// One maze task as an Env. Observations: "rgb" [3, H, W] and/or "symbolic" [4, S, S], uint8.
// The episode ends at the first goal reward (success) or after `horizon` steps.
class MazeEnv : public Env {
 public:
  MazeEnv(const MazeEnvOptions& options, const std::string& where);
  const Spec& spec() const override { return spec_; }
  const Observation& reset(const EpisodeConfig& config) override;
  StepResult step(const Action& action) override;
  const Observation& observation() const override { return obs_; }

  const TaskDef& task() const { return *task_; }
  const MazeEnvOptions& options() const { return options_; }
  double difficulty() const { return difficulty_; }
  const World& world() const { return world_; }
  const Pose& pose() const { return pose_; }
  int64_t episode_id() const { return episode_id_; }  // increments on every reset
  // Increments whenever a reset draws a new world (every reset unless world_episodes != 1).
  int64_t world_id() const { return world_id_; }
  int64_t world_episode() const { return world_episode_; }  // episodes of this world before this one
  int64_t episode_step() const { return steps_; }
  bool done() const { return done_; }
  // Re-renders the observation for the current pose (used after moving the agent in tests).
  void set_pose(const Pose& pose);
  // Replaces the running episode's world and puts the agent at its spawn (tests: hand-edited
  // worlds). The world id does not change: a kept world stays the edited one.
  void set_world(const World& world);

 private:
  void observe();

  MazeEnvOptions options_;
  std::string where_;
  const TaskDef* task_;
  const ActionSet* actions_;
  Spec spec_;
  double difficulty_;
  World world_;
  Pose pose_;
  Renderer renderer_;
  Observation obs_;
  int rgb_field_ = -1, symbolic_field_ = -1;
  bool occluded_ = false;
  std::vector<uint8_t> seen_;  // occluded view: the cells the camera sees (Renderer::visible_cells)
  int64_t episode_id_ = -1, steps_ = 0;
  int64_t world_id_ = -1, world_episode_ = 0;
  double return_ = 0.0;
  bool done_ = true;
};

// The MazeEnv under any wrappers, or nullptr when `env` is not a maze env.
MazeEnv* find_maze_env(Env& env);
const MazeEnv* find_maze_env(const Env& env);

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

namespace cec::core {
template <>
struct EnumNames<envs::maze::ObservationMode> {
  static std::vector<std::pair<envs::maze::ObservationMode, const char*>> values() {
    return {{envs::maze::ObservationMode::kRgb, "rgb"},
            {envs::maze::ObservationMode::kSymbolic, "symbolic"},
            {envs::maze::ObservationMode::kRgbSymbolic, "rgb+symbolic"}};
  }
};
template <>
struct EnumNames<envs::maze::SymbolicView> {
  static std::vector<std::pair<envs::maze::SymbolicView, const char*>> values() {
    return {{envs::maze::SymbolicView::kSeeThrough, "see_through"}, {envs::maze::SymbolicView::kOccluded, "occluded"}};
  }
};
}  // namespace cec::core
