// A reference to one recorded episode or demonstration (which file, which episode) together with
// the cheap metadata that curricula select and order by; the steps themselves stay on disk.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace cec::curricula {

struct EpisodeRef {
  int source = 0;       // index into the resolved curriculum's source files
  int64_t index = 0;    // episode position in its source (reader order; RoboMimic: integer demo order)
  std::string name;     // how errors and Batch::sources name it ("episode 12", "demo_7")
  std::string task;
  double difficulty = 0.0;
  int64_t stage = 0;    // learning stage: PPO update index (-1 unknown); RoboMimic: the demo number
  int64_t frames = -1;  // learning stage in environment frames (-1 unknown); breaks ties of stage
  double ret = 0.0;
  bool success = false;
  int64_t length = 0;   // number of steps (= actions); a terminal observation is not a step
};

// One level of a curriculum: its episodes in curriculum order.
struct Level {
  std::string name;
  std::vector<EpisodeRef> episodes;
};


}  // namespace cec::curricula
