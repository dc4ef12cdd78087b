// The modes of an evaluation config, as enumerations with their config-file names (read and
// written by name through core::EnumNames; a wrong name is refused by the config reader, naming
// the key and listing the accepted names).
#pragma once
#include <utility>
#include <vector>

#include "cec/core/enum_names.h"

namespace cec::eval {

// What `policy` names: "trained", a training run of `cec train` of any method (CEC, a baseline:
// config.yaml's method decides), or "ppo", a PPO source agent (an RL oracle). "trained" was named
// "cec" before 2026-12-25; that name is still read.
enum class PolicyKind { kTrained, kPpo };
// Which env family: the maze tasks (`env`) or Lift/Can (`manip`).
enum class Suite { kMaze, kManip };
// A GMM head's greedy action: robomimic's low-noise draw, or the most likely mode's mean.
enum class GmmEval { kLowNoise, kMode };
// Which checkpoints of a run folder: the newest, or every one (the best by plain success wins).
enum class CheckpointChoice { kNewest, kAll };
// How a run walks through difficulty levels: straight at the test level, a fixed number of
// episodes per lower level, or promotion after consecutive successes.
enum class SequencingMode { kNone, kFixed, kAuto };

}  // namespace cec::eval

namespace cec::core {
template <>
struct EnumNames<eval::PolicyKind> {
  static std::vector<std::pair<eval::PolicyKind, const char*>> values() {
    return {{eval::PolicyKind::kTrained, "trained"}, {eval::PolicyKind::kPpo, "ppo"}};
  }
  static std::vector<std::pair<eval::PolicyKind, const char*>> former() { return {{eval::PolicyKind::kTrained, "cec"}}; }
};
template <>
struct EnumNames<eval::Suite> {
  static std::vector<std::pair<eval::Suite, const char*>> values() {
    return {{eval::Suite::kMaze, "maze"}, {eval::Suite::kManip, "manip"}};
  }
};
template <>
struct EnumNames<eval::GmmEval> {
  static std::vector<std::pair<eval::GmmEval, const char*>> values() {
    return {{eval::GmmEval::kLowNoise, "low_noise"}, {eval::GmmEval::kMode, "mode"}};
  }
};
template <>
struct EnumNames<eval::CheckpointChoice> {
  static std::vector<std::pair<eval::CheckpointChoice, const char*>> values() {
    return {{eval::CheckpointChoice::kNewest, "newest"}, {eval::CheckpointChoice::kAll, "all"}};
  }
};
template <>
struct EnumNames<eval::SequencingMode> {
  static std::vector<std::pair<eval::SequencingMode, const char*>> values() {
    return {{eval::SequencingMode::kNone, "none"}, {eval::SequencingMode::kFixed, "fixed"},
            {eval::SequencingMode::kAuto, "auto"}};
  }
};
}  // namespace cec::core
