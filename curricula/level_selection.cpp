// Level selection over episode metadata.
#include "curricula/level_selection.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "cec/core/error.h"

namespace cec::curricula {

namespace {

bool difficulty_matches(double d, const std::vector<double>& accepted) {
  if (accepted.empty()) return true;
  for (double a : accepted)
    if (std::fabs(d - a) <= 1e-9 * std::max(1.0, std::fabs(a))) return true;
  return false;
}

std::string criteria(const LevelSpec& s) {
  std::ostringstream os;
  os << "episodes with";
  if (!s.task.empty()) os << " task '" << s.task << "'";
  if (!s.difficulties.empty()) {
    os << " difficulty in {";
    for (size_t i = 0; i < s.difficulties.size(); ++i) os << (i ? ", " : "") << s.difficulties[i];
    os << "}";
  }
  if (s.stage_min >= 0 || s.stage_max >= 0)
    os << " stage in [" << (s.stage_min >= 0 ? std::to_string(s.stage_min) : "-inf") << ", "
       << (s.stage_max >= 0 ? std::to_string(s.stage_max) : "inf") << "]";
  if (!s.filter_keys.empty()) {
    os << " filter keys";
    for (const auto& k : s.filter_keys) os << " '" << k << "'";
  }
  if (s.success != "any") os << " success " << s.success;
  if (os.str() == "episodes with") return "episodes";
  return os.str();
}

// What the candidates hold, so that a user sees why nothing matched.
std::string inventory(const std::vector<EpisodeRef>& c) {
  if (c.empty()) return "no episodes at all";
  std::set<std::string> tasks;
  std::set<double> diffs;
  int64_t smin = c.front().stage, smax = c.front().stage, succ = 0;
  for (const auto& e : c) {
    tasks.insert(e.task);
    diffs.insert(e.difficulty);
    smin = std::min(smin, e.stage);
    smax = std::max(smax, e.stage);
    succ += e.success ? 1 : 0;
  }
  std::ostringstream os;
  os << c.size() << " episodes with tasks {";
  size_t i = 0;
  for (const auto& t : tasks) os << (i++ ? ", " : "") << "'" << t << "'";
  os << "}, difficulties {";
  i = 0;
  for (double d : diffs) os << (i++ ? ", " : "") << d;
  os << "}, stages [" << smin << ", " << smax << "], " << succ << " successful";
  return os.str();
}

}  // namespace

std::vector<int64_t> evenly_spaced(int64_t n, int64_t k) {
  check(k >= 1 && k <= n, "evenly_spaced: need 1 <= k <= n");
  std::vector<int64_t> out;
  if (k == 1) return {n - 1};
  // Rounded positions of i * (n - 1) / (k - 1): the step is >= 1, so they are distinct.
  for (int64_t i = 0; i < k; ++i) out.push_back((i * (n - 1) * 2 + (k - 1)) / (2 * (k - 1)));
  return out;
}

std::vector<Level> select_levels(const LevelSpec& spec, size_t level_index, std::vector<EpisodeRef> candidates,
                                 const std::string& where, const std::string& sources_desc) {
  const std::string at = level_label(spec, level_index);
  const std::string inv = inventory(candidates);
  std::vector<EpisodeRef> kept;
  for (auto& e : candidates) {
    if (!spec.task.empty() && e.task != spec.task) continue;
    if (!difficulty_matches(e.difficulty, spec.difficulties)) continue;
    if (spec.stage_min >= 0 && e.stage < spec.stage_min) continue;
    if (spec.stage_max >= 0 && e.stage > spec.stage_max) continue;
    if (spec.success == "true" && !e.success) continue;
    if (spec.success == "false" && e.success) continue;
    kept.push_back(std::move(e));
  }
  if (kept.empty()) fail_input(where, at + " (sources " + sources_desc + ")", criteria(spec), "none among " + inv);

  auto by_file = [](const EpisodeRef& a, const EpisodeRef& b) {
    return std::make_pair(a.source, a.index) < std::make_pair(b.source, b.index);
  };
  if (spec.order == "stage")
    std::stable_sort(kept.begin(), kept.end(), [&](const EpisodeRef& a, const EpisodeRef& b) {
      if (a.stage != b.stage) return a.stage < b.stage;
      if (a.frames != b.frames) return a.frames < b.frames;
      return by_file(a, b);
    });
  else
    std::stable_sort(kept.begin(), kept.end(), by_file);

  const int64_t n = static_cast<int64_t>(kept.size());
  if (spec.pick != "all") {
    if (spec.count > n)
      fail_input(where, at + " (sources " + sources_desc + ")",
                 "at least " + std::to_string(spec.count) + " " + criteria(spec) + " to pick " + spec.pick + " " +
                     std::to_string(spec.count),
                 std::to_string(n));
    std::vector<EpisodeRef> picked;
    if (spec.pick == "even") {
      for (int64_t i : evenly_spaced(n, spec.count)) picked.push_back(kept[i]);
    } else if (spec.pick == "first") {
      picked.assign(kept.begin(), kept.begin() + spec.count);
    } else {
      picked.assign(kept.end() - spec.count, kept.end());
    }
    kept = std::move(picked);
  }

  const int64_t total = static_cast<int64_t>(kept.size());
  if (spec.split > total)
    fail_input(where, at + ".split", "at most as many levels as selected episodes (" + std::to_string(total) + ")",
               std::to_string(spec.split));
  std::vector<Level> out;
  const std::string base = spec.name.empty() ? "level " + std::to_string(level_index + 1) : spec.name;
  for (int64_t p = 0; p < spec.split; ++p) {
    // Part p holds [p*total/split, (p+1)*total/split): sizes differ by at most one.
    const int64_t lo = p * total / spec.split, hi = (p + 1) * total / spec.split;
    Level l;
    l.name = spec.split == 1 ? base : base + " [" + std::to_string(p + 1) + "/" + std::to_string(spec.split) + "]";
    l.episodes.assign(kept.begin() + lo, kept.begin() + hi);
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace cec::curricula
