// Validation of curriculum specifications.
#include "curricula/curriculum_spec.h"

#include <set>

#include "cec/core/error.h"

namespace cec::curricula {

std::string level_label(const LevelSpec& level, size_t i) {
  return "levels[" + std::to_string(i) + "]" + (level.name.empty() ? "" : " '" + level.name + "'");
}

void validate(const CurriculumSpec& spec, const std::string& where) {
  if (spec.levels.empty()) fail_input(where, "levels", "at least one level", "none");
  for (size_t i = 0; i < spec.levels.size(); ++i) {
    const LevelSpec& l = spec.levels[i];
    const std::string at = level_label(l, i);
    auto one_of = [&](const std::string& key, const std::string& value, const std::set<std::string>& ok) {
      if (ok.count(value)) return;
      std::string list;
      for (const auto& o : ok) list += (list.empty() ? "" : ", ") + o;
      fail_input(where, at + "." + key, "one of " + list, "'" + value + "'");
    };
    one_of("success", l.success, {"any", "true", "false"});
    one_of("order", l.order, {"stage", "file"});
    one_of("pick", l.pick, {"all", "even", "first", "last"});
    if (l.pick != "all" && l.count < 1)
      fail_input(where, at + ".count", "a positive count for pick '" + l.pick + "'", std::to_string(l.count));
    if (l.pick == "all" && l.count != 0)
      fail_input(where, at + ".count", "0 (count only applies to pick even/first/last)", std::to_string(l.count));
    if (l.split < 1) fail_input(where, at + ".split", "a positive number of levels", std::to_string(l.split));
    if (l.stage_min >= 0 && l.stage_max >= 0 && l.stage_min > l.stage_max)
      fail_input(where, at + ".stage_min/stage_max", "stage_min <= stage_max",
                 std::to_string(l.stage_min) + " > " + std::to_string(l.stage_max));
    if (l.sources.empty() && spec.sources.empty())
      fail_input(where, at + ".sources", "source files (here or in the curriculum's sources)", "none");
    for (const auto& k : l.filter_keys)
      if (k.empty()) fail_input(where, at + ".filter_keys", "non-empty filter key names", "an empty name");
  }
}

}  // namespace cec::curricula
