// Selecting one level's episodes from candidate episode references: filters by task, difficulty,
// stage and success, orders, thins (evenly spaced, first or last N) and optionally splits into
// consecutive levels. Pure over metadata, so it is tested on hand-built references.
#pragma once
#include <string>
#include <vector>

#include "curricula/curriculum_spec.h"
#include "curricula/episode_ref.h"

namespace cec::curricula {

// `candidates` are the episodes of the level's sources that passed its filter keys; `where` names
// the spec and `sources_desc` the files in errors. Returns `spec.split` levels, in order. A level
// that selects nothing, or fewer than `count` episodes, is an InputError.
std::vector<Level> select_levels(const LevelSpec& spec, size_t level_index, std::vector<EpisodeRef> candidates,
                                 const std::string& where, const std::string& sources_desc);

// Positions of `k` evenly spaced items among `n` (first and last included), strictly increasing.
std::vector<int64_t> evenly_spaced(int64_t n, int64_t k);

}  // namespace cec::curricula
