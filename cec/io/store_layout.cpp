// File names of an episode store and the folder scan that finds its committed episodes, shared by
// the writer (to continue after the last one) and the reader (to open them).
#include "cec/io/store_layout.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <regex>

#include "cec/core/error.h"
#include "cec/core/fs.h"

namespace fs = std::filesystem;

namespace cec::io {

namespace store {

namespace {
std::string ep_name(int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%08" PRId64, index);
  return buf;
}
}  // namespace

std::string marker_text() { return std::string(kMarker) + " " + std::to_string(kEpisodeStoreVersion); }
std::string group_path(int64_t index) { return "/episodes/" + ep_name(index); }
std::string loose_file(int64_t index) { return "ep-" + ep_name(index) + ".h5"; }
std::string segment_file(int64_t first, int64_t last) {
  return "seg-" + ep_name(first) + "-" + ep_name(last) + ".h5";
}

Listing scan(const std::string& dir) {
  static const std::regex seg_re(R"(seg-(\d{8})-(\d{8})\.h5)");
  static const std::regex ep_re(R"(ep-(\d{8})\.h5)");
  Listing l;
  std::map<int64_t, std::string> loose;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    std::smatch m;
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0) {
      l.temporary.push_back(entry.path().string());
    } else if (std::regex_match(name, m, seg_re)) {
      l.segments.push_back({std::stoll(m[1]), std::stoll(m[2]), entry.path().string()});
    } else if (std::regex_match(name, m, ep_re)) {
      loose[std::stoll(m[1])] = entry.path().string();
    }
  }
  if (ec) fail_input(dir, "", "a readable store folder", ec.message());
  std::sort(l.segments.begin(), l.segments.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  int64_t next = 0;
  for (const auto& s : l.segments) {
    if (s.first != next || s.last < s.first) {
      fail_input(dir, fs::path(s.file).filename().string(),
                 "segments covering consecutive episodes from " + std::to_string(next),
                 "episodes " + std::to_string(s.first) + ".." + std::to_string(s.last) +
                     " (files were removed or copied in by hand)");
    }
    next = s.last + 1;
  }
  for (const auto& [index, file] : loose) {
    if (index < next) {
      l.covered.push_back(file);
    } else {
      l.loose[index] = file;
    }
  }
  for (const auto& [index, file] : l.loose) {
    if (index != next) {
      fail_input(dir, "episode " + std::to_string(next), "a committed file for every episode",
                 "no file holds it (next file: " + fs::path(file).filename().string() + ")");
    }
    ++next;
  }
  l.count = next;
  return l;
}

void check_marker(const std::string& dir) {
  const std::string marker = dir + "/" + kMarker;
  const std::string text = core::read_text(marker);
  const std::string expected = marker_text();
  if (text.rfind(expected, 0) != 0) {
    fail_input(marker, "", "'" + expected + "'", "'" + text.substr(0, 40) + "'");
  }
}

}  // namespace store

bool is_episode_store(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) && fs::exists(path + "/" + store::kMarker, ec);
}

}  // namespace cec::io
