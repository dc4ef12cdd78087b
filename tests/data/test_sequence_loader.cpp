// Tests of the prefetching loader on small stores written to /tmp: every step of a batch is the
// planned episode's recorded step (terminal observations dropped), level order, identical batches
// for 0, 1 or 2 worker threads, exact resume from state(), and the cache's byte bound.
#include <catch2/catch.hpp>

#include "../curricula/fixtures.h"
#include "cec/core/error.h"
#include "cec/data/sequence_loader.h"

using namespace cec::data;
using cec::testing::TempDir;

namespace {

// Three levels (difficulty 1, 2, 3) of 5 episodes each; episode tag = 100 * level + i, length
// 2 + (tag % 4) steps, every episode with a terminal observation.
void write_levels(const std::string& path) {
  std::vector<cec::io::Episode> eps;
  for (int l = 1; l <= 3; ++l)
    for (int i = 0; i < 5; ++i) {
      const int64_t tag = 100 * l + i;
      eps.push_back(cec::testing::tagged_episode(tag, 2 + tag % 4, "goal_maze", l, 10 * l + i));
    }
  cec::testing::write_store(path, eps);
}

DataOptions options(const std::string& store) {
  DataOptions o;
  o.curriculum.name = "test";
  o.curriculum.sources = {store};
  for (int l = 1; l <= 3; ++l) {
    cec::curricula::LevelSpec s;
    s.name = "d" + std::to_string(l);
    s.difficulties = {double(l)};
    o.curriculum.levels.push_back(s);
  }
  o.loader.chunk_len = 4;
  o.loader.batch_size = 3;
  o.loader.c_min = 1;
  o.loader.c_max = 3;
  o.loader.seed = 17;
  o.loader.threads = 0;
  return o;
}

bool same(const torch::Tensor& a, const torch::Tensor& b) {
  return a.sizes() == b.sizes() && a.scalar_type() == b.scalar_type() && a.equal(b);
}

bool same(const Batch& a, const Batch& b) {
  if (a.obs.size() != b.obs.size() || a.sources != b.sources || a.chunk_len != b.chunk_len) return false;
  for (const auto& [k, t] : a.obs)
    if (!b.obs.count(k) || !same(t, b.obs.at(k))) return false;
  return same(a.actions, b.actions) && same(a.prev_actions, b.prev_actions) && same(a.first, b.first) &&
         same(a.mask, b.mask) && same(a.episode, b.episode);
}

}  // namespace

TEST_CASE("every step of a batch is the planned episode's step, in level order, without terminals") {
  TempDir dir;
  write_levels(dir / "store");
  REQUIRE(cec::io::EpisodeReader(dir / "store").info(0).has_terminal_obs);  // there is something to drop
  auto loader = make_loader(options(dir / "store"), "test.yaml");
  CHECK(loader->obs_keys() == std::vector<std::string>{"pos", "rgb"});
  for (int64_t bi = 0; bi < 4; ++bi) {
    const Batch batch = loader->next();
    REQUIRE(batch.obs.at("rgb").scalar_type() == torch::kUInt8);
    REQUIRE(batch.obs.at("rgb").sizes().slice(2) == torch::IntArrayRef({3, 4, 5}));
    for (int64_t b = 0; b < batch.batch_size(); ++b) {
      // The expected steps, from the plan and the tagging rule alone.
      std::vector<std::pair<int64_t, int64_t>> expect;  // (tag, t)
      std::vector<int64_t> expect_episode;
      int prev_level = 0;
      const auto plan = loader->plan(bi, b);
      for (size_t i = 0; i < plan.size(); ++i) {
        REQUIRE(plan[i].level >= prev_level);
        prev_level = plan[i].level;
        const int64_t tag = 100 * (plan[i].level + 1) + plan[i].position;
        for (int64_t t = 0; t < 2 + tag % 4; ++t) {
          expect.emplace_back(tag, t);
          expect_episode.push_back(static_cast<int64_t>(i));
        }
      }
      const int64_t T = static_cast<int64_t>(expect.size());
      REQUIRE(batch.mask[b].sum().item<int64_t>() == T);
      auto pos = batch.obs.at("pos")[b];
      for (int64_t s = 0; s < batch.steps(); ++s) {
        if (s < T) {
          const auto [tag, t] = expect[s];
          REQUIRE(pos[s][0].item<float>() == float(tag));
          REQUIRE(pos[s][1].item<float>() == float(t));
          REQUIRE(batch.obs.at("rgb")[b][s].max().item<int64_t>() == (tag * 16 + t) % 200);
          REQUIRE(batch.actions[b][s].item<int64_t>() == tag * 1000 + t);
          REQUIRE(batch.episode[b][s].item<int64_t>() == expect_episode[s]);
          const int64_t prev = s == 0 ? -1 : expect[s - 1].first * 1000 + expect[s - 1].second;
          REQUIRE(batch.prev_actions[b][s].item<int64_t>() == prev);
          REQUIRE(batch.first[b][s].item<bool>() == (s == 0));
        } else {
          REQUIRE(!batch.mask[b][s].item<bool>());
          REQUIRE(batch.episode[b][s].item<int64_t>() == -1);
          REQUIRE(pos[s].abs().sum().item<float>() == 0.0f);  // zero padding, never the terminal (-1, -1)
        }
      }
      REQUIRE(batch.steps() % 4 == 0);
      CHECK(batch.sources[b].find("[d1] " + dir / "store") != std::string::npos);
    }
  }
}

TEST_CASE("the same seed gives the same batches with 0, 1 or 2 worker threads") {
  TempDir dir;
  write_levels(dir / "store");
  auto o = options(dir / "store");
  std::vector<Batch> ref;
  {
    auto l0 = make_loader(o, "t");
    for (int i = 0; i < 6; ++i) ref.push_back(l0->next());
  }
  for (int threads : {1, 2}) {
    o.loader.threads = threads;
    o.loader.prefetch = 3;
    o.loader.cache_bytes = threads == 1 ? 0 : int64_t(1) << 20;  // the cache must not matter either
    auto l = make_loader(o, "t");
    for (int i = 0; i < 6; ++i) CHECK(same(l->next(), ref[i]));
  }
  o.loader.seed = 18;
  auto other = make_loader(o, "t");
  bool differs = false;
  for (int i = 0; i < 6; ++i) differs |= !same(other->next(), ref[i]);
  CHECK(differs);
}

TEST_CASE("resuming from state() gives the same next batches") {
  TempDir dir;
  write_levels(dir / "store");
  auto o = options(dir / "store");
  o.loader.threads = 2;
  auto a = make_loader(o, "t");
  for (int i = 0; i < 3; ++i) a->next();
  const std::string st = a->state();
  CHECK(st == "batch=3");
  std::vector<Batch> after;
  for (int i = 0; i < 3; ++i) after.push_back(a->next());

  auto b = make_loader(o, "t");
  b->next();  // its own prefetch is under way; set_state must drop it
  b->set_state(st);
  for (int i = 0; i < 3; ++i) CHECK(same(b->next(), after[i]));
  a->set_state("batch=1");
  CHECK(same(a->next(), b->make_batch(1)));
  CHECK_THROWS_AS(a->set_state("epoch=2"), cec::InputError);
  CHECK_THROWS_AS(a->set_state("batch=-4"), cec::InputError);
}

TEST_CASE("the episode cache stays within its byte bound") {
  TempDir dir;
  write_levels(dir / "store");
  auto o = options(dir / "store");
  // Bytes of one loaded episode of T steps: pos 2 float32 + rgb 60 uint8 + action int64.
  const int64_t per_step = 2 * 4 + 60 + 8;
  o.loader.cache_bytes = 12 * per_step;  // two or three episodes of the 15
  o.loader.threads = 2;
  auto l = make_loader(o, "t");
  for (int i = 0; i < 20; ++i) l->next();
  const auto& c = l->cache();
  CHECK(c.peak_bytes() <= o.loader.cache_bytes);
  CHECK(c.bytes() <= o.loader.cache_bytes);
  CHECK(c.bytes() % per_step == 0);
  CHECK(c.entries() >= 1);
  CHECK(c.misses() > 15);  // episodes were evicted and read again
  CHECK(c.hits() > 0);

  EpisodeCache direct(100);
  int loads = 0;
  auto make = [&](int64_t T) {
    return [&, T] {
      ++loads;
      EpisodeSteps s;
      s.length = T;
      s.actions = torch::zeros({T}, torch::kInt64);  // 8 bytes per step
      return s;
    };
  };
  direct.get({0, 0}, make(5));   // 40 bytes
  direct.get({0, 1}, make(5));   // 80
  direct.get({0, 0}, make(5));   // hit; episode 1 is now the least recently used
  direct.get({0, 2}, make(5));   // evicts episode 1
  CHECK(direct.bytes() == 80);
  CHECK(loads == 3);
  direct.get({0, 0}, make(5));
  CHECK(loads == 3);
  direct.get({0, 1}, make(5));
  CHECK(loads == 4);
  direct.get({0, 9}, make(20));  // 160 bytes: returned, never cached
  CHECK(direct.bytes() <= 100);
  CHECK(direct.peak_bytes() <= 100);
}

TEST_CASE("shared C and consecutive picks reach the batches") {
  TempDir dir;
  write_levels(dir / "store");
  auto o = options(dir / "store");
  o.loader.shared_c = true;
  o.loader.consecutive = true;
  auto l = make_loader(o, "t");
  for (int64_t b = 0; b < 3; ++b) {
    const auto plan = l->plan(5, b);
    std::vector<int64_t> per_level(3, 0);
    for (size_t i = 0; i < plan.size(); ++i) {
      ++per_level[plan[i].level];
      if (i > 0 && plan[i].level == plan[i - 1].level) CHECK(plan[i].position == plan[i - 1].position + 1);
    }
    CHECK(per_level[0] == per_level[1]);
    CHECK(per_level[1] == per_level[2]);
  }
  const Batch batch = l->make_batch(5);
  for (int64_t b = 0; b < 3; ++b)
    CHECK(batch.episode[b].max().item<int64_t>() + 1 == static_cast<int64_t>(l->plan(5, b).size()));
}
