// The exploring demonstrator's recording (cec/rl/explorer_source.h): the store's episodes against a
// second code path (a fresh env with a kept world, replayed with the recorded actions, must show
// the recorded observations and end as recorded), its world bookkeeping, the summary against the
// store, the noise schedule, and a resumed recording equal to one written at once.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <cstring>
#include <set>

#include "../scratch.h"
#include "cec/core/error.h"
#include "cec/io/episode_reader.h"
#include "cec/rl/explorer_source.h"
#include "envs/maze/maze_env.h"

using cec::rl::ExplorerSourceOptions;
using cec::rl::record_explorer;

namespace explorer_source_test {

ExplorerSourceOptions small(int64_t worlds) {
  ExplorerSourceOptions o;
  o.env.task = "goal_maze";
  o.env.difficulty = 3;
  o.env.observation = cec::envs::maze::ObservationMode::kSymbolic;
  o.env.symbolic_view = cec::envs::maze::SymbolicView::kOccluded;
  o.env.horizon = 60;
  o.env.action_repeat = 3;
  o.worlds = worlds;
  o.episodes_per_world = 3;
  o.seed = 5;
  return o;
}

int64_t extra(const cec::io::EpisodeInfo& info, const char* key) { return std::get<int64_t>(info.extra.at(key)); }

}  // namespace explorer_source_test

using namespace explorer_source_test;

TEST_CASE("explorer source: episodes replay on a kept world, worlds in blocks, summary from the store", "[rl]") {
  const std::string store = cec::test::fresh_path("rl", "explorer_source/episodes");
  const ExplorerSourceOptions o = small(4);
  const auto summary = record_explorer(o, store, "test");
  cec::io::EpisodeReader reader(store);
  REQUIRE(reader.size() == 12);
  CHECK(summary.episodes == 12);
  std::vector<double> by_k(3, 0.0);
  auto opts = o.env;
  opts.world_episodes = 3;
  auto env = cec::envs::maze::make_env(opts, "replay");
  for (int64_t i = 0; i < reader.size(); ++i) {
    const auto ep = reader.read(i);
    CHECK(extra(ep.info, "world") == i / 3);
    CHECK(extra(ep.info, "world_episode") == i % 3);
    CHECK(ep.info.stage_update == i);
    by_k[static_cast<size_t>(i % 3)] += ep.info.success ? 0.25 : 0.0;
    // Replay: the world of the block's first seed, the recorded actions.
    cec::envs::EpisodeConfig c;
    c.seed = static_cast<uint64_t>(ep.info.seed);
    const cec::envs::Observation* obs = &env->reset(c);
    const auto& sym = ep.obs.at("symbolic");
    const int64_t T = ep.actions.size(0);
    bool success = false;
    for (int64_t t = 0; t < T; ++t) {
      const auto want = sym[t].contiguous();
      REQUIRE(std::memcmp(obs->data(0), want.data_ptr<uint8_t>(), static_cast<size_t>(want.numel())) == 0);
      const auto r = env->step(ep.actions[t].item<int64_t>());
      obs = r.obs;
      REQUIRE(r.done == (t == T - 1));
      success = r.success;
    }
    CHECK(success == ep.info.success);
  }
  for (size_t k = 0; k < 3; ++k) CHECK(summary.success_by_world_episode[k] == Approx(by_k[k]));
  // A world's later episodes know the goal: no longer than its first when that one succeeded.
  for (int64_t w = 0; w < 4; ++w)
    if (reader.info(3 * w).success) CHECK(reader.info(3 * w + 1).length <= reader.info(3 * w).length);
}

TEST_CASE("explorer source: a resumed recording equals one written at once, noise schedule, bad options", "[rl]") {
  const std::string whole = cec::test::fresh_path("rl", "explorer_source_whole/episodes");
  const std::string resumed = cec::test::fresh_path("rl", "explorer_source_resumed/episodes");
  ExplorerSourceOptions o = small(3);
  o.noise_start = 0.6;
  o.noise_end = 0.0;
  record_explorer(o, whole, "test");
  ExplorerSourceOptions first_two = o;
  first_two.worlds = 2;
  record_explorer(first_two, resumed, "test");
  record_explorer(o, resumed, "test");
  cec::io::EpisodeReader a(whole), b(resumed);
  REQUIRE(a.size() == 9);
  REQUIRE(b.size() == 9);
  for (int64_t i = 0; i < 9; ++i) {
    const auto ea = a.read(i), eb = b.read(i);
    CHECK(torch::equal(ea.actions, eb.actions));
    CHECK(torch::equal(ea.obs.at("symbolic"), eb.obs.at("symbolic")));
    CHECK(ea.info.stage_frames == eb.info.stage_frames);  // counted on from the stored episodes
    CHECK(std::get<double>(ea.info.extra.at("noise")) == Approx(0.6 * (1.0 - (i % 3) / 2.0)));
  }
  // A resume inside a world: the world's stored episodes are played again for the demonstrator's
  // memory (here the first two of world 0, written by a recording of two episodes per world).
  const std::string noiseless = cec::test::fresh_path("rl", "explorer_source_noiseless/episodes");
  const std::string mid = cec::test::fresh_path("rl", "explorer_source_mid/episodes");
  const ExplorerSourceOptions plain = small(2);
  record_explorer(plain, noiseless, "test");
  ExplorerSourceOptions two = small(1);
  two.episodes_per_world = 2;
  record_explorer(two, mid, "test");
  record_explorer(plain, mid, "test");
  cec::io::EpisodeReader c(noiseless), m(mid);
  REQUIRE(m.size() == 6);
  for (int64_t i = 0; i < 6; ++i) {
    const auto ec = c.read(i), em = m.read(i);
    CHECK(torch::equal(ec.actions, em.actions));
    CHECK(ec.info.stage_frames == em.info.stage_frames);
  }
  // Once complete, a second call writes nothing and keeps the store.
  record_explorer(o, resumed, "test");
  CHECK(cec::io::EpisodeReader(resumed).size() == 9);
  ExplorerSourceOptions fewer = o;
  fewer.worlds = 2;
  CHECK_THROWS_WITH(record_explorer(fewer, resumed, "test"), Catch::Contains("at most 6"));
  // DART labels: the same executed path (same observations), the demonstrator's action recorded
  // where the random one was executed, the executed one everywhere else.
  const std::string executed = cec::test::fresh_path("rl", "explorer_source_executed/episodes");
  const std::string dart = cec::test::fresh_path("rl", "explorer_source_dart/episodes");
  ExplorerSourceOptions e = small(2);
  e.noise_start = e.noise_end = 0.3;
  record_explorer(e, executed, "test");
  e.demonstrator_labels = true;
  record_explorer(e, dart, "test");
  cec::io::EpisodeReader ex(executed), da(dart);
  REQUIRE(ex.size() == da.size());
  int64_t differ = 0, steps = 0;
  for (int64_t i = 0; i < ex.size(); ++i) {
    const auto a = ex.read(i), b = da.read(i);
    REQUIRE(torch::equal(a.obs.at("symbolic"), b.obs.at("symbolic")));
    differ += a.actions.ne(b.actions).sum().item<int64_t>();
    steps += a.actions.size(0);
  }
  CHECK(differ > 0);
  CHECK(differ < steps * 3 / 10 + 5);  // at most the noisy steps (30%) differ
  ExplorerSourceOptions bad = o;
  bad.noise_end = 1.5;
  CHECK_THROWS_WITH(cec::rl::validate(bad, "cfg.yaml"), Catch::Contains("cfg.yaml") && Catch::Contains("noise_end"));
  bad = o;
  bad.env.task = "watermaze";
  CHECK_THROWS_WITH(cec::rl::validate(bad, "cfg.yaml"), Catch::Contains("env.task") && Catch::Contains("grid task"));
  // keep_world false: every episode its own world, replayed from its own seed on a fresh env.
  const std::string fresh = cec::test::fresh_path("rl", "explorer_source_fresh/episodes");
  ExplorerSourceOptions f = small(2);
  f.keep_world = false;
  record_explorer(f, fresh, "test");
  cec::io::EpisodeReader fr(fresh);
  REQUIRE(fr.size() == 6);
  std::set<int64_t> seeds;
  for (int64_t i = 0; i < 6; ++i) {
    const auto ep = fr.read(i);
    seeds.insert(ep.info.seed);
    auto env = cec::envs::maze::make_env(f.env, "replay");  // world_episodes 1
    cec::envs::EpisodeConfig c;
    c.seed = static_cast<uint64_t>(ep.info.seed);
    const cec::envs::Observation* obs = &env->reset(c);
    for (int64_t t = 0; t < ep.actions.size(0); ++t) {
      const auto want = ep.obs.at("symbolic")[t].contiguous();
      REQUIRE(std::memcmp(obs->data(0), want.data_ptr<uint8_t>(), static_cast<size_t>(want.numel())) == 0);
      obs = env->step(ep.actions[t].item<int64_t>()).obs;
    }
  }
  CHECK(seeds.size() == 6);
  bad = o;
  bad.episodes_per_world = 0;
  CHECK_THROWS_WITH(cec::rl::validate(bad, "cfg.yaml"), Catch::Contains("episodes_per_world"));
}
