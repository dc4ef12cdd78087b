// A reference to one recorded episode or demonstration (which file, which episode) together with
// the cheap metadata that curricula select and order by; the steps themselves stay on disk.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "cec/io/episode_source.h"

namespace cec::curricula {

// The file's own metadata (io::SourceEpisode: index, name, task, difficulty, stage, frames, ret,
// success, length) and which file of the curriculum it is in.
struct EpisodeRef : io::SourceEpisode {
  int source = 0;  // index into the resolved curriculum's source files
};

// One level of a curriculum: its episodes in curriculum order.
struct Level {
  std::string name;
  std::vector<EpisodeRef> episodes;
};


}  // namespace cec::curricula
