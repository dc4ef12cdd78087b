// Listing the loader's sequences (sequence_listing.h).
#include "cec/data/sequence_listing.h"

#include <cstdio>

#include "cec/core/json.h"

namespace cec::data {

int64_t ListedSequence::steps() const {
  int64_t s = 0;
  for (const auto& e : episodes) s += e.length;
  return s;
}

std::vector<ListedSequence> list_sequences(const SequenceLoader& loader, int64_t count) {
  const auto& c = loader.curriculum();
  const int64_t batch = loader.options().batch_size;
  std::vector<ListedSequence> out;
  for (int64_t k = 0; k < count; ++k) {
    ListedSequence s;
    s.batch = k / batch;
    s.row = k % batch;
    for (const auto& p : loader.plan(s.batch, s.row)) {
      const auto& level = c.levels.at(static_cast<size_t>(p.level));
      const curricula::EpisodeRef& e = level.episodes.at(static_cast<size_t>(p.position));
      s.episodes.push_back({p.level, level.name, c.files.at(static_cast<size_t>(e.source))->path(), e.index, e.name,
                            e.stage, e.difficulty, e.success, e.length});
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::string sequences_text(const std::vector<ListedSequence>& sequences) {
  std::string out;
  char buf[512];
  for (size_t k = 0; k < sequences.size(); ++k) {
    const auto& s = sequences[k];
    std::snprintf(buf, sizeof buf, "seq %zu (batch %lld, row %lld): %zu episodes, %lld steps", k,
                  static_cast<long long>(s.batch), static_cast<long long>(s.row), s.episodes.size(),
                  static_cast<long long>(s.steps()));
    out += buf;
    // One file for the whole sequence: named once, episodes as #<index>.
    bool one_file = true;
    for (const auto& e : s.episodes) one_file = one_file && e.source == s.episodes.front().source;
    if (one_file && !s.episodes.empty()) out += ", from " + s.episodes.front().source;
    for (const auto& e : s.episodes) {
      std::snprintf(buf, sizeof buf, " | L%d %s#%lld stage %lld d %g success %d len %lld", e.level + 1,
                    one_file ? "" : e.source.c_str(), static_cast<long long>(e.index), static_cast<long long>(e.stage),
                    e.difficulty, e.success ? 1 : 0, static_cast<long long>(e.length));
      out += buf;
    }
    out += "\n";
  }
  return out;
}

std::string sequences_json_lines(const std::vector<ListedSequence>& sequences) {
  std::string out;
  for (size_t k = 0; k < sequences.size(); ++k) {
    const auto& s = sequences[k];
    std::vector<core::JsonLine> episodes;
    for (const auto& e : s.episodes)
      episodes.push_back(core::JsonLine()
                             .add("level", e.level)
                             .add("level_name", e.level_name)
                             .add("source", e.source)
                             .add("index", e.index)
                             .add("name", e.name)
                             .add("stage", e.stage)
                             .add("difficulty", e.difficulty)
                             .add("success", e.success)
                             .add("length", e.length));
    out += core::JsonLine()
               .add("sequence", static_cast<int64_t>(k))
               .add("batch", s.batch)
               .add("row", s.row)
               .add("steps", s.steps())
               .add("episodes", episodes)
               .str() +
           "\n";
  }
  return out;
}

}  // namespace cec::data
