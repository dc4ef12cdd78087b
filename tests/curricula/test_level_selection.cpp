// Tests of level selection over hand-built episode references: filters, stage order, evenly
// spaced / first / last picks, splitting into levels, and the errors for levels that select nothing.
#include <catch2/catch.hpp>

#include "cec/core/error.h"
#include "curricula/level_selection.h"

using namespace cec::curricula;

namespace {

EpisodeRef ref(int source, int64_t index, const std::string& task, double difficulty, int64_t stage, bool success) {
  EpisodeRef e;
  e.source = source;
  e.index = index;
  e.name = "episode " + std::to_string(index);
  e.task = task;
  e.difficulty = difficulty;
  e.stage = stage;
  e.success = success;
  e.length = 10;
  return e;
}

std::vector<int64_t> stages(const Level& l) {
  std::vector<int64_t> s;
  for (const auto& e : l.episodes) s.push_back(e.stage);
  return s;
}

}  // namespace

TEST_CASE("evenly spaced positions include both ends and are distinct") {
  CHECK(evenly_spaced(10, 1) == std::vector<int64_t>{9});
  CHECK(evenly_spaced(10, 2) == std::vector<int64_t>{0, 9});
  CHECK(evenly_spaced(10, 4) == std::vector<int64_t>{0, 3, 6, 9});
  CHECK(evenly_spaced(5, 5) == std::vector<int64_t>{0, 1, 2, 3, 4});
  for (int64_t n = 1; n < 60; ++n)
    for (int64_t k = 1; k <= n; ++k) {
      const auto p = evenly_spaced(n, k);
      REQUIRE(p.size() == static_cast<size_t>(k));
      for (size_t i = 1; i < p.size(); ++i) REQUIRE(p[i] > p[i - 1]);
      REQUIRE(p.back() == n - 1);
      // Each position is within half a step of the ideal i*(n-1)/(k-1).
      if (k > 1)
        for (int64_t i = 0; i < k; ++i)
          REQUIRE(std::abs(p[i] - double(i) * (n - 1) / (k - 1)) <= 0.5);
    }
}

TEST_CASE("filters by task, difficulty, stage and success, ordered by stage") {
  std::vector<EpisodeRef> c;
  // Stored out of stage order across two files.
  c.push_back(ref(1, 0, "goal_maze", 5, 30, true));
  c.push_back(ref(0, 0, "goal_maze", 5, 20, false));
  c.push_back(ref(0, 1, "goal_maze", 10, 25, true));
  c.push_back(ref(0, 2, "watermaze", 5, 10, true));
  c.push_back(ref(1, 1, "goal_maze", 5, 5, true));
  c.push_back(ref(1, 2, "goal_maze", 5, 40, true));
  LevelSpec s;
  s.task = "goal_maze";
  s.difficulties = {5};
  s.stage_min = 5;
  s.stage_max = 30;
  auto levels = select_levels(s, 0, c, "spec", "files");
  REQUIRE(levels.size() == 1);
  CHECK(stages(levels[0]) == std::vector<int64_t>{5, 20, 30});
  s.success = "true";
  CHECK(stages(select_levels(s, 0, c, "spec", "files")[0]) == std::vector<int64_t>{5, 30});
  s.success = "false";
  CHECK(stages(select_levels(s, 0, c, "spec", "files")[0]) == std::vector<int64_t>{20});
  // File order: by (source, index).
  LevelSpec f;
  f.order = "file";
  f.task = "goal_maze";
  const auto lf = select_levels(f, 0, c, "spec", "files")[0];
  CHECK(stages(lf) == std::vector<int64_t>{20, 25, 30, 5, 40});
}

TEST_CASE("pick even / first / last and split into consecutive levels by stage") {
  std::vector<EpisodeRef> c;
  for (int64_t i = 0; i < 20; ++i) c.push_back(ref(0, i, "t", 1, 19 - i, true));  // stored newest first
  LevelSpec s;
  s.pick = "even";
  s.count = 5;
  auto even = select_levels(s, 0, c, "spec", "files")[0];
  CHECK(stages(even) == std::vector<int64_t>{0, 5, 10, 14, 19});
  s.pick = "last";
  s.count = 3;
  CHECK(stages(select_levels(s, 0, c, "spec", "files")[0]) == std::vector<int64_t>{17, 18, 19});
  s.pick = "first";
  CHECK(stages(select_levels(s, 0, c, "spec", "files")[0]) == std::vector<int64_t>{0, 1, 2});

  LevelSpec lp;
  lp.name = "lp";
  lp.pick = "even";
  lp.count = 11;
  lp.split = 3;
  const auto parts = select_levels(lp, 0, c, "spec", "files");
  REQUIRE(parts.size() == 3);
  CHECK(parts[0].name == "lp [1/3]");
  size_t total = 0;
  int64_t last = -1;
  for (const auto& p : parts) {
    CHECK((p.episodes.size() == 3 || p.episodes.size() == 4));
    for (const auto& e : p.episodes) {
      CHECK(e.stage > last);  // levels are consecutive stage ranges
      last = e.stage;
    }
    total += p.episodes.size();
  }
  CHECK(total == 11);
}

TEST_CASE("a level that selects nothing names the spec, the level, the criteria and what exists") {
  std::vector<EpisodeRef> c{ref(0, 0, "goal_maze", 5, 1, true), ref(0, 1, "goal_maze", 10, 2, true)};
  LevelSpec s;
  s.name = "hard";
  s.task = "goal_maze";
  s.difficulties = {15};
  CHECK_THROWS_AS(select_levels(s, 2, c, "td.yaml", "data/x"), cec::InputError);
  CHECK_THROWS_WITH(select_levels(s, 2, c, "td.yaml", "data/x"),
                    Catch::Contains("td.yaml") && Catch::Contains("levels[2] 'hard'") &&
                        Catch::Contains("difficulty in {15}") && Catch::Contains("difficulties {5, 10}") &&
                        Catch::Contains("data/x"));
  LevelSpec many;
  many.pick = "last";
  many.count = 3;
  CHECK_THROWS_WITH(select_levels(many, 0, c, "td.yaml", "data/x"),
                    Catch::Contains("at least 3") && Catch::Contains("found 2"));
  CHECK_THROWS_AS(select_levels(s, 0, {}, "td.yaml", "data/x"), cec::InputError);
}

TEST_CASE("spec validation rejects bad enumerations and counts") {
  CurriculumSpec spec;
  spec.sources = {"a"};
  CHECK_THROWS_AS(validate(spec, "x.yaml"), cec::InputError);  // no levels
  spec.levels.resize(1);
  CHECK_NOTHROW(validate(spec, "x.yaml"));
  spec.levels[0].pick = "evenly";
  CHECK_THROWS_WITH(validate(spec, "x.yaml"), Catch::Contains("levels[0].pick") && Catch::Contains("'evenly'"));
  spec.levels[0].pick = "last";
  CHECK_THROWS_WITH(validate(spec, "x.yaml"), Catch::Contains("levels[0].count"));
  spec.levels[0].count = 4;
  spec.levels[0].success = "yes";
  CHECK_THROWS_WITH(validate(spec, "x.yaml"), Catch::Contains("success"));
  spec.levels[0].success = "any";
  spec.levels[0].stage_min = 9;
  spec.levels[0].stage_max = 3;
  CHECK_THROWS_AS(validate(spec, "x.yaml"), cec::InputError);
}
