// The maze task env: options checking, reset from a seed, stepping, observations.
#include "envs/maze/maze_env.h"

#include <cmath>

#include "cec/core/error.h"
#include "envs/wrappers.h"

namespace cec::envs::maze {

MazeEnv::MazeEnv(const MazeEnvOptions& o, const std::string& where)
    : options_(o), where_(where), task_(&find_task(o.task, where)), actions_(&action_set(task_->kind)),
      renderer_(std::max(1, o.height), std::max(1, o.width)) {
  difficulty_ = o.difficulty < 0 ? task_->test_difficulty : o.difficulty;
  check_difficulty(*task_, difficulty_, where);
  const bool rgb = has_rgb(o.observation);
  const bool sym = has_symbolic(o.observation);
  if (rgb && (o.height < 8 || o.width < 8 || o.height > 1024 || o.width > 1024))
    fail_input(where, "height/width", "image sides in [8, 1024]", std::to_string(o.height) + "x" + std::to_string(o.width));
  if (sym && (o.symbolic_size < 3 || o.symbolic_size % 2 == 0 || o.symbolic_size > 63))
    fail_input(where, "symbolic_size", "an odd integer in [3, 63]", std::to_string(o.symbolic_size));
  occluded_ = sym && o.symbolic_view == SymbolicView::kOccluded;
  if (occluded_ && (o.height < 8 || o.width < 8 || o.height > 1024 || o.width > 1024))
    fail_input(where, "height/width", "camera sides in [8, 1024] (the occluded symbolic view sees what it sees)",
               std::to_string(o.height) + "x" + std::to_string(o.width));
  if (o.horizon < 0) fail_input(where, "horizon", "an integer >= 0 (0 = task default)", std::to_string(o.horizon));
  if (o.world_episodes < 0)
    fail_input(where, "world_episodes", "an integer >= 0 (1 = a fresh world every episode, 0 = one world for the env's life)",
               std::to_string(o.world_episodes));
  spec_.task = task_->name;
  if (rgb) {
    rgb_field_ = static_cast<int>(spec_.observations.size());
    spec_.observations.push_back({"rgb", {3, o.height, o.width}, core::DType::kUInt8});
  }
  if (sym) {
    symbolic_field_ = static_cast<int>(spec_.observations.size());
    spec_.observations.push_back({"symbolic", {kSymbolicChannels, o.symbolic_size, o.symbolic_size}, core::DType::kUInt8});
  }
  spec_.action = ActionSpec::discrete(actions_->names);
  spec_.horizon = o.horizon > 0 ? o.horizon : task_->horizon;
  obs_ = make_observation(spec_);
}

const Observation& MazeEnv::reset(const EpisodeConfig& config) {
  bool new_level = false;
  if (!std::isnan(config.difficulty)) {
    check_difficulty(*task_, config.difficulty, where_);
    new_level = config.difficulty != difficulty_;
    difficulty_ = config.difficulty;
  }
  const int64_t keep = options_.world_episodes;
  if (world_id_ < 0 || new_level || keep == 1 || (keep > 1 && world_episode_ + 1 >= keep)) {
    world_ = make_world(*task_, difficulty_, config.seed);  // motion never changes a world
    ++world_id_;
    world_episode_ = 0;
  } else {
    ++world_episode_;
  }
  pose_ = world_.spawn;
  ++episode_id_;
  steps_ = 0;
  return_ = 0.0;
  done_ = false;
  observe();
  return obs_;
}

StepResult MazeEnv::step(const Action& action) {
  check_action(spec_, action, where_ + " (" + task_->name + ")");
  check(!done_, "MazeEnv::step: the episode is over; call reset() first");
  apply_motion(world_, pose_, actions_->motions[action.index]);
  ++steps_;
  StepResult r;
  r.success = at_goal(world_, pose_);
  r.reward = r.success ? static_cast<float>(world_.goal_reward) : 0.0f;
  return_ += r.reward;
  r.info.timeout = !r.success && steps_ >= spec_.horizon;
  r.done = done_ = r.success || r.info.timeout;
  r.info.episode_step = steps_;
  r.info.raw_reward = r.reward;
  r.info.episode_return = return_;
  r.info.difficulty = difficulty_;
  observe();
  r.obs = &obs_;
  return r;
}

void MazeEnv::set_pose(const Pose& pose) {
  pose_ = pose;
  observe();
}

void MazeEnv::set_world(const World& world) {
  world_ = world;
  set_pose(world_.spawn);
}

void MazeEnv::observe() {
  if (rgb_field_ >= 0) renderer_.render_rgb(world_, pose_, obs_.data(rgb_field_));
  if (symbolic_field_ < 0) return;
  if (occluded_) renderer_.visible_cells(world_, pose_, seen_);
  render_symbolic(world_, pose_, options_.symbolic_size, obs_.data(symbolic_field_), occluded_ ? &seen_ : nullptr);
}

MazeEnv* find_maze_env(Env& env) {
  Env* e = &env;
  for (;;) {
    if (auto* m = dynamic_cast<MazeEnv*>(e)) return m;
    auto* w = dynamic_cast<Wrapper*>(e);
    if (!w) return nullptr;
    e = &w->inner();
  }
}

const MazeEnv* find_maze_env(const Env& env) { return find_maze_env(const_cast<Env&>(env)); }

const std::vector<std::string>& task_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& t : task_defs()) n.push_back(t.name);
    return n;
  }();
  return names;
}

std::vector<double> paper_difficulties(const std::string& task) { return find_task(task, "maze task").paper_levels; }

std::unique_ptr<Env> make_env(const MazeEnvOptions& options, const std::string& where) {
  if (options.action_repeat < 1)
    fail_input(where, "action_repeat", "an integer >= 1", std::to_string(options.action_repeat));
  // The horizon counts agent decisions: with action repeat k the inner env runs k times as long.
  MazeEnvOptions inner = options;
  if (options.action_repeat > 1 && options.horizon >= 0)
    inner.horizon = (options.horizon > 0 ? options.horizon : find_task(options.task, where).horizon) * options.action_repeat;
  std::unique_ptr<Env> env = std::make_unique<MazeEnv>(inner, where);
  if (options.action_repeat > 1) env = std::make_unique<ActionRepeat>(std::move(env), options.action_repeat);
  if (options.reward_shaping) env = std::make_unique<RewardShaping>(std::move(env));
  return env;
}

}  // namespace cec::envs::maze
