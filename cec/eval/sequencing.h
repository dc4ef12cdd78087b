// How one evaluation run walks through difficulty levels (paper §3.3): straight at the test level,
// fixed sequencing (a fixed number of episodes at each lower level first) or auto sequencing
// (promote after k consecutive successes, or after a cap). Only test-level episodes are scored.
#pragma once
#include <string>
#include <vector>

#include "cec/eval/eval_modes.h"

namespace cec::eval {

struct SequencingOptions {
  // none: every episode at the test level; fixed; auto.
  SequencingMode mode = SequencingMode::kNone;
  // Lower levels climbed before the test level, easiest first (for example 5, 10, 15 rooms).
  std::vector<double> levels;
  double test_difficulty = -1.0;  // < 0: the task's test value
  int test_episodes = 100;        // scored episodes per run (paper: 100, Irreversible Path 50)
  int fixed_episodes = 3;         // fixed: episodes at each lower level (release: 3, IP 2)
  int auto_successes = 3;         // auto: consecutive successes that promote (paper: 3, IP 2)
  int auto_cap = 100;             // auto: episodes after which a level is left anyway

  template <class V>
  void fields(V& v) {
    v("mode", mode);
    v("levels", levels);
    v("test_difficulty", test_difficulty);
    v("test_episodes", test_episodes);
    v("fixed_episodes", fixed_episodes);
    v("auto_successes", auto_successes);
    v("auto_cap", auto_cap);
  }
  // Throws cec::InputError naming the key for a non-positive count.
  void validate(const std::string& where) const;
};

// The state machine of one run. Its state is local to the run: nothing carries over to the next
// run (the release leaked fixed sequencing's episode count into later runs).
class Sequencer {
 public:
  Sequencer(const SequencingOptions& options, double test_difficulty);
  bool finished() const { return test_done_ >= options_.test_episodes; }
  bool at_test_level() const { return level_ >= static_cast<int>(options_.levels.size()); }
  // Difficulty of the next episode.
  double difficulty() const;
  // Index of the current level (lower levels 0.., the test level last).
  int level() const { return level_; }
  // Records the outcome of the episode just played at difficulty().
  void record(bool success);

 private:
  SequencingOptions options_;
  double test_difficulty_;
  int level_ = 0, at_level_ = 0, streak_ = 0, test_done_ = 0;
};

}  // namespace cec::eval
