// How one evaluation run walks through difficulty levels.
#include "cec/eval/sequencing.h"

#include "cec/core/error.h"

namespace cec::eval {

void SequencingOptions::validate(const std::string& where) const {
  if (test_episodes <= 0)
    fail_input(where, "sequencing.test_episodes", "a positive count", std::to_string(test_episodes));
  if (mode == SequencingMode::kFixed && fixed_episodes <= 0)
    fail_input(where, "sequencing.fixed_episodes", "a positive count", std::to_string(fixed_episodes));
  if (mode == SequencingMode::kAuto && (auto_successes <= 0 || auto_cap <= 0))
    fail_input(where, "sequencing.auto_successes/auto_cap", "positive counts",
               std::to_string(auto_successes) + "/" + std::to_string(auto_cap));
}

Sequencer::Sequencer(const SequencingOptions& options, double test_difficulty)
    : options_(options), test_difficulty_(test_difficulty) {
  if (options_.mode == SequencingMode::kNone) options_.levels.clear();
}

double Sequencer::difficulty() const { return at_test_level() ? test_difficulty_ : options_.levels[level_]; }

void Sequencer::record(bool success) {
  if (at_test_level()) {
    ++test_done_;
    return;
  }
  ++at_level_;
  streak_ = success ? streak_ + 1 : 0;
  const bool promote = options_.mode == SequencingMode::kFixed
                           ? at_level_ >= options_.fixed_episodes
                           : (streak_ >= options_.auto_successes || at_level_ >= options_.auto_cap);
  if (promote) {
    ++level_;
    at_level_ = streak_ = 0;
  }
}

}  // namespace cec::eval
