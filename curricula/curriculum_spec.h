// The curriculum specification: an ordered list of levels, each selecting episodes from dataset
// files by task, difficulty, stage range, RoboMimic filter keys and success, then ordering and
// thinning them. Filled from YAML (scripts/configs/curricula/*.yaml) through the fields() visitors.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace cec::curricula {

struct LevelSpec {
  std::string name;                  // shown in errors and summaries; default "level <i>"
  // Files (or glob patterns) relative to CurriculumSpec::data_dir; empty: the curriculum's sources.
  std::vector<std::string> sources;
  std::string task;                  // episode-store task name; empty: any task
  std::vector<double> difficulties;  // accepted difficulties (exact to 1e-9 relative); empty: any
  int64_t stage_min = -1;            // inclusive learning-stage range; -1: unbounded
  int64_t stage_max = -1;
  // RoboMimic filter keys (mask/<key>); a demo must be listed under every one (intersection).
  std::vector<std::string> filter_keys;
  std::string success = "any";       // "any", "true" (successful only) or "false" (failed only)
  std::string order = "stage";       // "stage": by learning stage (ties: file, index); "file": as stored
  std::string pick = "all";          // "all", "even" (count evenly spaced), "first" or "last" (count)
  int64_t count = 0;                 // episodes kept by even/first/last
  // Cut the picked episodes, in order, into this many consecutive levels of (nearly) equal size:
  // the learning-progress curriculum is one run's episodes split by stage.
  int64_t split = 1;

  template <class V>
  void fields(V& v) {
    v("name", name);
    v("sources", sources);
    v("task", task);
    v("difficulties", difficulties);
    v("stage_min", stage_min);
    v("stage_max", stage_max);
    v("filter_keys", filter_keys);
    v("success", success);
    v("order", order);
    v("pick", pick);
    v("count", count);
    v("split", split);
  }
};

struct CurriculumSpec {
  std::string name;
  // Base folder of relative source paths. Written in a config file, a relative data_dir is
  // relative to that file's folder (config::load_with_overrides with path keys); given as a
  // command-line override, relative to the working directory.
  std::string data_dir = ".";
  std::vector<std::string> sources;  // default sources of levels that list none
  std::vector<LevelSpec> levels;

  template <class V>
  void fields(V& v) {
    v("name", name);
    v("data_dir", data_dir);
    v("sources", sources);
    v("levels", levels);
  }
};

// Checks the values a YAML file can get wrong (enumerations, counts, ranges); `where` names the spec
// (its file) in the InputError.
void validate(const CurriculumSpec& spec, const std::string& where);

// "level <i> '<name>'" for messages.
std::string level_label(const LevelSpec& level, size_t i);

}  // namespace cec::curricula
