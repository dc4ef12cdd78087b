// Resolving curriculum specs against dataset files.
#include "curricula/curriculum_resolver.h"

#include <glob.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "cec/core/error.h"
#include "cec/io/episode_store.h"
#include "cec/io/robomimic.h"
#include "curricula/level_selection.h"

namespace cec::curricula {

namespace {

std::vector<std::string> expand(const std::string& data_dir, const std::string& pattern, const std::string& where,
                                const std::string& at) {
  const std::string full = (!pattern.empty() && pattern[0] == '/') || data_dir.empty() || data_dir == "."
                               ? pattern
                               : data_dir + "/" + pattern;
  if (full.find_first_of("*?[") == std::string::npos) return {full};
  glob_t g{};
  const int rc = glob(full.c_str(), 0, nullptr, &g);
  std::vector<std::string> out;
  if (rc == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  if (out.empty()) fail_input(where, at + ".sources", "files matching '" + full + "'", "no match");
  std::sort(out.begin(), out.end());
  return out;
}

// A `cec collect ppo` run folder stands for the episode store it records (<run>/episodes), so a
// preset can name what `--out` was given; a collection run as N ranks (`cec launch`) stands for its
// N shards <run>/rank_<r>/episodes, in rank order; anything else is taken as written.
std::vector<std::string> source_paths(const std::string& path) {
  if (io::is_episode_store(path) || io::is_robomimic_file(path)) return {path};
  const std::string store = path + "/episodes";
  if (io::is_episode_store(store)) return {store};
  std::vector<std::pair<long, std::string>> shards;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(path, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("rank_", 0) != 0 || name.size() == 5 ||
          name.find_first_not_of("0123456789", 5) != std::string::npos)
        continue;
      const std::string shard = entry.path().string() + "/episodes";
      if (io::is_episode_store(shard)) shards.emplace_back(std::stol(name.substr(5)), shard);
    }
  }
  if (shards.empty()) return {path};
  std::sort(shards.begin(), shards.end());
  std::vector<std::string> out;
  for (auto& [rank, shard] : shards) out.push_back(std::move(shard));
  return out;
}

}  // namespace

int64_t ResolvedCurriculum::num_episodes() const {
  int64_t n = 0;
  for (const auto& l : levels) n += static_cast<int64_t>(l.episodes.size());
  return n;
}

std::vector<int64_t> ResolvedCurriculum::level_sizes() const {
  std::vector<int64_t> s;
  for (const auto& l : levels) s.push_back(static_cast<int64_t>(l.episodes.size()));
  return s;
}

std::vector<std::string> ResolvedCurriculum::level_names() const {
  std::vector<std::string> s;
  for (const auto& l : levels) s.push_back(l.name);
  return s;
}

std::string ResolvedCurriculum::describe(const EpisodeRef& e) const {
  return files.at(e.source)->path() + " " + e.name;
}

std::string ResolvedCurriculum::summary() const {
  std::ostringstream os;
  os << "curriculum '" << name << "': " << levels.size() << " levels, " << num_episodes() << " episodes\n";
  for (size_t i = 0; i < levels.size(); ++i) {
    const auto& l = levels[i];
    int64_t smin = INT64_MAX, smax = INT64_MIN, steps = 0, succ = 0;
    for (const auto& e : l.episodes) {
      smin = std::min(smin, e.stage);
      smax = std::max(smax, e.stage);
      steps += e.length;
      succ += e.success ? 1 : 0;
    }
    os << "  " << (i + 1) << ". " << l.name << ": " << l.episodes.size() << " episodes, stages [" << smin << ", "
       << smax << "], " << steps << " steps, " << succ << " successful\n";
  }
  return os.str();
}

std::pair<ResolvedCurriculum, ResolvedCurriculum> split_holdout(const ResolvedCurriculum& curriculum, double fraction,
                                                                int64_t block) {
  check(fraction >= 0.0 && fraction <= 0.5, "split_holdout: fraction must be in [0, 0.5]");
  block = std::max<int64_t>(1, block);
  ResolvedCurriculum train = curriculum, held = curriculum;
  if (fraction == 0.0) {
    for (auto& l : held.levels) l.episodes.clear();
    return {train, held};
  }
  const int64_t k = std::max<int64_t>(2, std::llround(1.0 / fraction));
  for (size_t li = 0; li < curriculum.levels.size(); ++li) {
    const auto& all = curriculum.levels[li].episodes;
    auto& tr = train.levels[li].episodes;
    auto& ho = held.levels[li].episodes;
    tr.clear();
    ho.clear();
    const int64_t n = (static_cast<int64_t>(all.size()) + block - 1) / block;  // units
    for (int64_t i = 0; i < n; ++i) {
      const bool out = n >= 2 && (i % k == k / 2 || (n <= k / 2 && i == n - 1));
      const int64_t end = std::min<int64_t>(static_cast<int64_t>(all.size()), (i + 1) * block);
      for (int64_t j = i * block; j < end; ++j) (out ? ho : tr).push_back(all[j]);
    }
  }
  return {train, held};
}

ResolvedCurriculum resolve_curriculum(const CurriculumSpec& spec, const std::string& where) {
  validate(spec, where);
  ResolvedCurriculum out;
  out.name = spec.name;
  std::map<std::string, int> index_of;
  for (size_t li = 0; li < spec.levels.size(); ++li) {
    const LevelSpec& level = spec.levels[li];
    const std::string at = level_label(level, li);
    const auto& patterns = level.sources.empty() ? spec.sources : level.sources;
    std::vector<int> used;
    std::string desc;
    for (const auto& p : patterns)
      for (const auto& matched : expand(spec.data_dir, p, where, at))
        for (const std::string& path : source_paths(matched)) {
          auto it = index_of.find(path);
          if (it == index_of.end()) {
            const int idx = static_cast<int>(out.files.size());
            out.files.push_back(std::make_shared<const SourceFile>(path, idx));
            it = index_of.emplace(path, idx).first;
          }
          if (std::find(used.begin(), used.end(), it->second) == used.end()) {
            used.push_back(it->second);
            desc += (desc.empty() ? "" : ", ") + path;
          }
        }
    std::vector<EpisodeRef> candidates;
    for (int src : used) {
      const SourceFile& f = *out.files[src];
      if (level.filter_keys.empty()) {
        candidates.insert(candidates.end(), f.episodes().begin(), f.episodes().end());
        continue;
      }
      // A demo must be listed under every filter key of the level.
      std::vector<int64_t> keep = f.filter(level.filter_keys[0]);
      for (size_t k = 1; k < level.filter_keys.size(); ++k) {
        const auto other = f.filter(level.filter_keys[k]);
        std::vector<int64_t> both;
        std::set_intersection(keep.begin(), keep.end(), other.begin(), other.end(), std::back_inserter(both));
        keep = std::move(both);
      }
      for (int64_t pos : keep) candidates.push_back(f.episodes()[pos]);
    }
    for (auto& l : select_levels(level, li, std::move(candidates), where, desc)) {
      for (const auto& e : l.episodes)
        if (e.length <= 0)
          fail_input(out.files[e.source]->path(), e.name + " (in " + l.name + ")", "an episode with at least one step",
                     "length " + std::to_string(e.length));
      out.levels.push_back(std::move(l));
    }
  }
  return out;
}

}  // namespace cec::curricula
