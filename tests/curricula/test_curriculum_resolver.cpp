// Tests of resolving curriculum specs against real files: globs, several sources per level,
// RoboMimic filter-key intersections, level order, and the errors for bad sources and selections.
#include <catch2/catch.hpp>

#include <algorithm>

#include "cec/core/error.h"
#include "curricula/curriculum_resolver.h"
#include "fixtures.h"

using namespace cec::curricula;
using cec::testing::TempDir;

namespace {

LevelSpec level(const std::string& name, const std::string& task, std::vector<double> diffs) {
  LevelSpec l;
  l.name = name;
  l.task = task;
  l.difficulties = std::move(diffs);
  return l;
}

}  // namespace

TEST_CASE("task-difficulty levels from one store per difficulty found by a glob, in spec order") {
  TempDir dir;
  // Two stores; difficulties interleaved across them.
  std::vector<cec::io::Episode> a, b;
  for (int i = 0; i < 6; ++i) a.push_back(cec::testing::tagged_episode(i, 3, "goal_maze", i % 2 ? 10 : 5, i));
  for (int i = 0; i < 4; ++i) b.push_back(cec::testing::tagged_episode(10 + i, 3, "goal_maze", 15, i));
  cec::testing::write_store(dir / "goal_maze_td_a", a);
  cec::testing::write_store(dir / "goal_maze_td_b", b);
  CurriculumSpec spec;
  spec.name = "td";
  spec.data_dir = dir.path;
  spec.sources = {"goal_maze_td*"};
  spec.levels = {level("hard", "goal_maze", {15}), level("easy", "goal_maze", {5}), level("mid", "goal_maze", {10})};
  spec.levels[1].pick = "last";
  spec.levels[1].count = 2;
  const auto r = resolve_curriculum(spec, "td.yaml");
  REQUIRE(r.files.size() == 2);
  REQUIRE(r.levels.size() == 3);
  CHECK(r.levels[0].name == "hard");  // spec order is level order, whatever the difficulty
  CHECK(r.level_sizes() == std::vector<int64_t>{4, 2, 3});
  // "last 2 by stage" of the difficulty-5 episodes (stages 0, 2, 4) are stages 2 and 4.
  CHECK(r.levels[1].episodes[0].stage == 2);
  CHECK(r.levels[1].episodes[1].stage == 4);
  for (const auto& e : r.levels[0].episodes) CHECK(r.files[e.source]->path() == dir / "goal_maze_td_b");
  CHECK(r.describe(r.levels[0].episodes[0]) == dir / "goal_maze_td_b" + " episode 0");
  CHECK(r.summary().find("3 levels, 9 episodes") != std::string::npos);
}

TEST_CASE("expertise levels from RoboMimic filter keys, intersected") {
  TempDir dir;
  const std::string f = dir / "mh.hdf5";
  cec::testing::write_robomimic(f, {3, 4, 5, 3, 4, 5},
                                {{"worse", {"demo_1", "demo_2"}},
                                 {"okay", {"demo_3", "demo_4"}},
                                 {"better", {"demo_5", "demo_6"}},
                                 {"train", {"demo_1", "demo_3", "demo_4", "demo_6"}}});
  CurriculumSpec spec;
  spec.sources = {f};
  for (const char* k : {"worse", "okay", "better"}) {
    LevelSpec l;
    l.name = k;
    l.filter_keys = {k, "train"};
    l.order = "file";
    spec.levels.push_back(l);
  }
  const auto r = resolve_curriculum(spec, "expertise.yaml");
  REQUIRE(r.level_sizes() == std::vector<int64_t>{1, 2, 1});
  CHECK(r.levels[0].episodes[0].name == "demo_1");
  CHECK(r.levels[1].episodes[0].name == "demo_3");
  CHECK(r.levels[1].episodes[1].name == "demo_4");
  CHECK(r.levels[1].episodes[0].length == 5);  // lengths come from num_samples
  CHECK(r.levels[1].episodes[1].length == 3);
  CHECK(r.levels[2].episodes[0].name == "demo_6");
}

TEST_CASE("bad sources and selections are input errors naming the file and key") {
  TempDir dir;
  const std::string f = dir / "mh.hdf5";
  cec::testing::write_robomimic(f, {3, 3}, {{"worse", {"demo_1"}}});
  cec::testing::add_empty_filter_key(f, "okay");
  cec::testing::write_store(dir / "store", {cec::testing::tagged_episode(0, 2, "goal_maze", 5, 0)});

  CurriculumSpec spec;
  spec.levels.resize(1);

  spec.sources = {dir / "missing.h5"};
  CHECK_THROWS_WITH(resolve_curriculum(spec, "s.yaml"),
                    Catch::Contains("missing.h5") && Catch::Contains("no such file"));
  spec.sources = {dir / "nothing*"};
  CHECK_THROWS_WITH(resolve_curriculum(spec, "s.yaml"), Catch::Contains("s.yaml") && Catch::Contains("no match"));

  spec.sources = {f};
  spec.levels[0].filter_keys = {"okay"};
  CHECK_THROWS_AS(resolve_curriculum(spec, "s.yaml"), cec::InputError);
  CHECK_THROWS_WITH(resolve_curriculum(spec, "s.yaml"), Catch::Contains("mh.hdf5") && Catch::Contains("okay"));
  spec.levels[0].filter_keys = {"absent"};
  CHECK_THROWS_WITH(resolve_curriculum(spec, "s.yaml"), Catch::Contains("mh.hdf5") && Catch::Contains("absent"));

  spec.sources = {dir / "store"};
  spec.levels[0].filter_keys = {"worse"};
  CHECK_THROWS_WITH(resolve_curriculum(spec, "s.yaml"), Catch::Contains("RoboMimic"));
  spec.levels[0].filter_keys.clear();
  spec.levels[0].task = "watermaze";
  CHECK_THROWS_WITH(resolve_curriculum(spec, "s.yaml"),
                    Catch::Contains("task 'watermaze'") && Catch::Contains("tasks {'goal_maze'}"));

  const std::string junk = dir / "junk.h5";
  { std::ofstream(junk) << "not hdf5"; }
  spec.sources = {junk};
  spec.levels[0].task.clear();
  CHECK_THROWS_WITH(resolve_curriculum(spec, "s.yaml"), Catch::Contains("junk.h5"));
}

TEST_CASE("split_holdout keeps every k-th episode of each level apart, in order, never a whole level") {
  ResolvedCurriculum r;
  for (int64_t n : {1, 2, 10, 25}) {
    Level l;
    l.name = "n" + std::to_string(n);
    for (int64_t i = 0; i < n; ++i) {
      EpisodeRef e;
      e.index = 100 * n + i;
      l.episodes.push_back(e);
    }
    r.levels.push_back(l);
  }
  auto indices = [](const Level& l) {
    std::vector<int64_t> v;
    for (const auto& e : l.episodes) v.push_back(e.index % 100);
    return v;
  };
  const auto [train, held] = split_holdout(r, 0.1);  // k = 10: positions 5, 15, 25, ...
  CHECK(indices(held.levels[0]).empty());             // a single episode stays in training
  CHECK(indices(held.levels[1]) == std::vector<int64_t>{1});  // short level: its last episode
  CHECK(indices(held.levels[2]) == std::vector<int64_t>{5});
  CHECK(indices(held.levels[3]) == std::vector<int64_t>{5, 15});
  CHECK(indices(train.levels[3]).size() == 23);
  for (size_t li = 0; li < r.levels.size(); ++li) {
    // Disjoint, and together the level in its order.
    auto all = indices(train.levels[li]);
    for (auto i : indices(held.levels[li])) all.push_back(i);
    std::sort(all.begin(), all.end());
    CHECK(all == indices(r.levels[li]));
    CHECK_FALSE(train.levels[li].episodes.empty());
  }
  const auto [same, none] = split_holdout(r, 0.0);
  CHECK(same.num_episodes() == r.num_episodes());
  CHECK(none.num_episodes() == 0);
  CHECK_THROWS(split_holdout(r, 0.7));
}

TEST_CASE("split_holdout by blocks keeps whole blocks on either side") {
  ResolvedCurriculum r;
  Level l;
  for (int64_t i = 0; i < 23; ++i) {
    EpisodeRef e;
    e.index = i;
    l.episodes.push_back(e);
  }
  r.levels.push_back(l);
  auto indices = [](const Level& lv) {
    std::vector<int64_t> v;
    for (const auto& e : lv.episodes) v.push_back(e.index);
    return v;
  };
  // Blocks of 5: [0,5) [5,10) [10,15) [15,20) [20,23); k = 2 holds out blocks 1 and 3.
  const auto [train, held] = split_holdout(r, 0.5, 5);
  CHECK(indices(held.levels[0]) == std::vector<int64_t>{5, 6, 7, 8, 9, 15, 16, 17, 18, 19});
  CHECK(indices(train.levels[0]) == std::vector<int64_t>{0, 1, 2, 3, 4, 10, 11, 12, 13, 14, 20, 21, 22});
  // Block 1 is the per-episode rule.
  const auto [t1, h1] = split_holdout(r, 0.5, 1);
  const auto [t0, h0] = split_holdout(r, 0.5);
  CHECK(indices(h1.levels[0]) == indices(h0.levels[0]));
  CHECK(indices(h0.levels[0]).front() == 1);
}

TEST_CASE("a `cec collect ppo` run folder stands for its episodes/ store, globs included") {
  TempDir dir;
  std::vector<cec::io::Episode> a;
  for (int i = 0; i < 4; ++i) a.push_back(cec::testing::tagged_episode(i, 3, "goal_maze", 5, i));
  std::filesystem::create_directories(dir / "goal_maze_td");
  cec::testing::write_store(dir / "goal_maze_td/episodes", a);
  CurriculumSpec spec;
  spec.name = "td";
  spec.data_dir = dir.path;
  spec.levels = {level("easy", "goal_maze", {5})};
  for (const std::string source : {"goal_maze_td", "goal_maze_td*", "goal_maze_td/episodes"}) {
    INFO(source);
    spec.sources = {source};
    const auto r = resolve_curriculum(spec, "td.yaml");
    REQUIRE(r.files.size() == 1);
    CHECK(r.files[0]->path() == dir / "goal_maze_td/episodes");
    CHECK(r.level_sizes() == std::vector<int64_t>{4});
  }
  // A collection run as ranks (`cec launch -- cec collect ppo --out X`) is X/rank_<r>/episodes:
  // X stands for every shard, in rank order (rank_10 after rank_2), as one source.
  std::vector<std::string> expected;
  for (int r : {0, 2, 10}) {
    std::vector<cec::io::Episode> shard;
    for (int i = 0; i < r + 1; ++i) shard.push_back(cec::testing::tagged_episode(i, 3, "goal_maze", 5, i));
    const std::string store = dir / ("sharded/rank_" + std::to_string(r) + "/episodes");
    std::filesystem::create_directories(std::filesystem::path(store).parent_path());
    cec::testing::write_store(store, shard);
    expected.push_back(store);
  }
  std::filesystem::create_directories(dir / "sharded/rank_x/episodes");  // not a shard name: ignored
  spec.sources = {"sharded"};
  const auto sharded = resolve_curriculum(spec, "td.yaml");
  REQUIRE(sharded.files.size() == 3);
  for (size_t i = 0; i < 3; ++i) CHECK(sharded.files[i]->path() == expected[i]);
  CHECK(sharded.level_sizes() == std::vector<int64_t>{1 + 3 + 11});

  // A folder that is neither a store nor a run folder is still an error naming it.
  std::filesystem::create_directories(dir / "empty_run");
  spec.sources = {"empty_run"};
  CHECK_THROWS_WITH(resolve_curriculum(spec, "td.yaml"), Catch::Contains("empty_run") && Catch::Contains("neither layout"));
}
