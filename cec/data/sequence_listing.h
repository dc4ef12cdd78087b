// What a training config's loader feeds the model, listed: the episodes of its first sequences
// (`cec dataset sequences`), each with its level, file, episode index and the metadata curricula
// order by. Sequence k is row k % batch_size of batch k / batch_size, exactly as training draws it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "cec/data/sequence_loader.h"

namespace cec::data {

struct ListedEpisode {
  int level = 0;           // 0-based level of the curriculum
  std::string level_name;
  std::string source;      // the file (episode store folder or RoboMimic file)
  int64_t index = 0;       // episode index in the store (RoboMimic: demo position)
  std::string name;        // "episode 12", "demo_7"
  int64_t stage = 0;       // learning stage (PPO update index; RoboMimic: demo number)
  double difficulty = 0;
  bool success = false;
  int64_t length = 0;      // steps
};

struct ListedSequence {
  int64_t batch = 0, row = 0;
  std::vector<ListedEpisode> episodes;
  int64_t steps() const;
};

// The first `count` sequences the loader builds (metadata only: no episode is read).
std::vector<ListedSequence> list_sequences(const SequenceLoader& loader, int64_t count);

// One line per sequence: "seq K (batch B, row R): N episodes, S steps[, from <file>] | L<level>
// [<file>]#<index> stage <s> d <difficulty> success <0|1> len <T> | ..." (the file once when the
// whole sequence comes from one file, else per episode).
std::string sequences_text(const std::vector<ListedSequence>& sequences);
// One JSON object per line: {"sequence", "batch", "row", "steps", "episodes": [{"level",
// "level_name", "source", "index", "name", "stage", "difficulty", "success", "length"}, ...]}.
std::string sequences_json_lines(const std::vector<ListedSequence>& sequences);

}  // namespace cec::data
