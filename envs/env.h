// The environment interface shared by both suites (the maze tasks with discrete actions, Lift and
// Can with continuous ones), the vectorised env, PPO and the evaluator: a constant Spec,
// reset(EpisodeConfig) -> observation, step(action).
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "cec/core/array_spec.h"

namespace cec::envs {

// The actions an env takes: either `num_actions` discrete actions (integers in [0, num_actions),
// with names) or continuous vectors of `dim` floats within [low[i], high[i]] per dimension.
struct ActionSpec {
  int num_actions = 0;             // discrete: > 0; continuous: 0
  std::vector<std::string> names;  // discrete: num_actions names; continuous: dim names (may be empty)
  int dim = 0;                     // continuous: > 0; discrete: 0
  std::vector<float> low, high;    // continuous: dim bounds each

  bool continuous() const { return dim > 0; }
  // "7 discrete actions: 0=forward 1=backward ..." or "7-D continuous in [-1, 1] (dx dy ...)".
  std::string describe() const;
  static ActionSpec discrete(std::vector<std::string> names);
  static ActionSpec box(int dim, float low, float high, std::vector<std::string> names = {});
};

// One action: an index for a discrete spec, a vector of values for a continuous one. Implicit from
// either, so `env.step(3)` and `env.step(std::vector<float>{...})` both read naturally.
struct Action {
  int64_t index = -1;         // discrete
  std::vector<float> values;  // continuous
  Action(int64_t i) : index(i) {}  // NOLINT(google-explicit-constructor)
  Action(int i) : index(i) {}      // NOLINT(google-explicit-constructor)
  Action(std::vector<float> v) : values(std::move(v)), is_continuous_(true) {}  // NOLINT
  bool continuous() const { return is_continuous_; }
  std::string describe() const;

 private:
  bool is_continuous_ = false;
};

// What stays constant over the life of an env (MuJoCo's "model" side).
struct Spec {
  std::string task;                   // e.g. "goal_maze", "lift"
  std::vector<core::ObsSpec> observations;  // fields of every observation, in this order
  ActionSpec action;
  int horizon = 0;                    // episode length limit in agent steps

  // Index of the field called `name`, or -1.
  int field(const std::string& name) const {
    for (size_t i = 0; i < observations.size(); ++i)
      if (observations[i].key == name) return static_cast<int>(i);
    return -1;
  }
};

// One observation: a contiguous byte buffer per Spec::observations field, in the field's shape and
// dtype (row-major). Buffers are allocated once by the env and overwritten in place every step.
struct Observation {
  std::vector<std::vector<uint8_t>> fields;

  const uint8_t* data(size_t i) const { return fields[i].data(); }
  uint8_t* data(size_t i) { return fields[i].data(); }
  template <class T>
  const T* as(size_t i) const { return reinterpret_cast<const T*>(fields[i].data()); }
  bool operator==(const Observation& o) const { return fields == o.fields; }
};

// How the next episode is drawn. Every reset generates a fresh task configuration (maze layout,
// goal, spawn, platform...) from `seed` alone, so the same config always gives the same episode.
struct EpisodeConfig {
  uint64_t seed = 0;
  // The task's difficulty knob for this and later episodes (room count, spawn radius, built-in
  // difficulty); NaN keeps the current one. Checked against the task's valid range.
  double difficulty = std::nan("");
};

// Per-step diagnostics that do not belong in the reward.
struct StepInfo {
  int64_t episode_step = 0;     // steps taken in this episode, after this one
  double raw_reward = 0.0;      // reward before any shaping wrapper
  double episode_return = 0.0;  // sum of (shaped) rewards of this episode so far
  double difficulty = 0.0;      // difficulty knob of the running episode
  bool timeout = false;         // done because the horizon was reached (not a terminal state)
};

struct StepResult {
  const Observation* obs = nullptr;  // owned by the env; valid until its next reset() or step()
  float reward = 0.0f;
  bool done = false;     // episode over: first positive reward (success) or horizon
  bool success = false;  // the goal reward was obtained in this step
  StepInfo info;
};

class Env {
 public:
  virtual ~Env() = default;
  virtual const Spec& spec() const = 0;
  // Starts a new episode; returns its first observation (owned by the env).
  virtual const Observation& reset(const EpisodeConfig& config) = 0;
  // Advances one agent step. An action that does not fit spec().action (the other kind, a
  // discrete index outside [0, num_actions), a vector of the wrong size or with a non-finite
  // value) is a cec::InputError naming the spec; stepping after done without reset is a
  // cec::Error. Continuous values outside the bounds are clipped, as robosuite clips them.
  virtual StepResult step(const Action& action) = 0;
  // The current observation (the one returned by the last reset/step).
  virtual const Observation& observation() const = 0;
};

// Throws cec::InputError (where: `where`, key "action") unless `action` fits spec.action (see
// Env::step), with spec.action.describe() as the expected value.
void check_action(const Spec& spec, const Action& action, const std::string& where);

// Allocates an observation with one zeroed buffer per field of `spec`.
inline Observation make_observation(const Spec& spec) {
  Observation o;
  for (const auto& f : spec.observations) o.fields.emplace_back(f.bytes(), 0);
  return o;
}

}  // namespace cec::envs
