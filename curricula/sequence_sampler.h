// The curricular sequence sampler of paper eq. 1: for every level in order, draw C uniformly from
// the configured range and take C episodes of that level. It plans over level sizes only (which
// episode of which level), so the plan is cheap, exact and independent of any file.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "cec/core/rng.h"

namespace cec::curricula {

struct SamplerOptions {
  // C ~ U{c_min .. min(c_max, |level|)}: the paper's U{1..|L|} capped for memory.
  int64_t c_min = 1;
  int64_t c_max = 5;
  // false: a fresh C for every level (paper eq. 1); true: one C per sequence used for every level
  // (the public release), drawn from [c_min, min(c_max, smallest level)].
  bool shared_c = false;
  // false: C distinct episodes drawn at random, kept in level order; true: C consecutive episodes
  // of the level from a random start.
  bool consecutive = false;
  // Consecutive picks only. false: the start is uniform over [0, |level| - C], so all C episodes
  // fit (the release's maze datasets); true: the start is uniform over the whole level and the
  // window is cut at the level's end, so a window near the end holds fewer than C episodes (the
  // release's RoboMimic dataset).
  bool clip_at_end = false;
  // Consecutive picks only, > 1: windows start at multiples of window_stride only (draw k in
  // [0, (|level| - C) / stride], start k * stride), so with C <= stride a window never crosses
  // the boundary of a block of `stride` episodes: e.g. the worlds of a recording whose episodes
  // come in blocks of one world each (rl::record_explorer). 0 or 1: any start.
  int64_t window_stride = 0;
};

struct PlannedEpisode {
  int level = 0;
  int64_t position = 0;  // index into the level's episode list
  bool operator==(const PlannedEpisode& o) const { return level == o.level && position == o.position; }
};

class SequenceSampler {
 public:
  // Fails with an InputError (naming `where` and the level) when a level is empty or smaller than c_min.
  SequenceSampler(std::vector<int64_t> level_sizes, std::vector<std::string> level_names, SamplerOptions options,
                  const std::string& where);
  // The episodes of one sequence, level by level. All randomness comes from `rng`.
  std::vector<PlannedEpisode> sample(core::Rng& rng) const;
  // The same plan from any source of integers: draw(lo, hi) returns an integer in [lo, hi]. The
  // draws come in this order: the shared C (shared_c), then per level its C (unless shared), then
  // its start (consecutive) or its partial Fisher-Yates swaps (random picks, C draws). sample()
  // is sample_with(uniform_int of the rng); tests script the draws to check hand-made plans.
  std::vector<PlannedEpisode> sample_with(const std::function<int64_t(int64_t, int64_t)>& draw) const;
  // The inclusive range C is drawn from for `level` (for shared C: the same for all levels).
  std::pair<int64_t, int64_t> c_range(int level) const;
  const SamplerOptions& options() const { return options_; }
  int num_levels() const { return static_cast<int>(sizes_.size()); }

 private:
  std::vector<int64_t> sizes_;
  SamplerOptions options_;
  int64_t shared_hi_ = 0;
};

}  // namespace cec::curricula
