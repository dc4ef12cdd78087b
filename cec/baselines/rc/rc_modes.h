// The return-conditioned baselines' modes, as enumerations with their config-file names (read and
// written by name through core::EnumNames).
#pragma once
#include <utility>
#include <vector>

#include "cec/core/enum_names.h"

namespace cec::baselines::rc {

// How the evaluation sets the return-to-go token R: "release" (the public release: R =
// target_return at every step, never decremented) or "corrected" (training's semantics: R_t =
// target_return minus the reward received so far in the episode; for AT also the other train/test
// mismatches removed, at.h). Named "original" and "fixed" before 2026-12-25; those names are still
// read.
enum class ReturnMode { kRelease, kCorrected };
// The tokens of one step: DT's (R, s, a) or AT's (R, s, a, r, d).
enum class RcTokens { kDt, kAt };
// AT's timestep scheme: "chain" (the release: timesteps count over the whole chain) or "episode"
// (they restart at 0 in each trajectory).
enum class ChainTimesteps { kChain, kEpisode };

}  // namespace cec::baselines::rc

namespace cec::core {
template <>
struct EnumNames<baselines::rc::ReturnMode> {
  static std::vector<std::pair<baselines::rc::ReturnMode, const char*>> values() {
    return {{baselines::rc::ReturnMode::kRelease, "release"}, {baselines::rc::ReturnMode::kCorrected, "corrected"}};
  }
  static std::vector<std::pair<baselines::rc::ReturnMode, const char*>> former() {
    return {{baselines::rc::ReturnMode::kRelease, "original"}, {baselines::rc::ReturnMode::kCorrected, "fixed"}};
  }
};
template <>
struct EnumNames<baselines::rc::RcTokens> {
  static std::vector<std::pair<baselines::rc::RcTokens, const char*>> values() {
    return {{baselines::rc::RcTokens::kDt, "dt"}, {baselines::rc::RcTokens::kAt, "at"}};
  }
};
template <>
struct EnumNames<baselines::rc::ChainTimesteps> {
  static std::vector<std::pair<baselines::rc::ChainTimesteps, const char*>> values() {
    return {{baselines::rc::ChainTimesteps::kChain, "chain"}, {baselines::rc::ChainTimesteps::kEpisode, "episode"}};
  }
};
}  // namespace cec::core
