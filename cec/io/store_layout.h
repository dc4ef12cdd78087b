// The folder layout of an episode store (docs/formats.md): the marker file, the writer's lock, the
// committed single-episode and segment files, and the scan that lists them consistently.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace cec::io {

// Version written as the root attribute `cec_format_version` of every file of a store.
inline constexpr int64_t kEpisodeStoreVersion = 1;

// True when `path` is an episode store folder (holds the store marker file).
bool is_episode_store(const std::string& path);

namespace store {

inline constexpr const char* kMarker = "cec_episode_store";  // file in the folder, "cec_episode_store <version>"
inline constexpr const char* kLock = "writer.lock";          // flocked by the one writer

std::string marker_text();                 // the marker's first line, without the newline
std::string group_path(int64_t index);     // "/episodes/00000012" inside any file holding it
std::string loose_file(int64_t index);     // "ep-00000012.h5": one committed episode
std::string segment_file(int64_t first, int64_t last);  // "seg-00000000-00000063.h5"

// The committed files of a store as found in its folder.
struct Listing {
  struct Segment {
    int64_t first, last;
    std::string file;
  };
  std::vector<Segment> segments;         // sorted by first
  std::map<int64_t, std::string> loose;  // index -> file, only those not covered by a segment
  std::vector<std::string> covered;      // loose files already merged into a segment
  std::vector<std::string> temporary;    // *.tmp leftovers of a killed writer
  int64_t count = 0;                     // episodes 0..count-1
};

// Lists `dir`; an InputError when the segments or the loose files leave a gap.
Listing scan(const std::string& dir);
// An InputError unless `dir`'s marker names this format version.
void check_marker(const std::string& dir);

}  // namespace store
}  // namespace cec::io
