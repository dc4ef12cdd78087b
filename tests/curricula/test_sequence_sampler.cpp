// Tests of the curricular sequence sampler (paper eq. 1): C is uniform over its range, levels stay
// in order, consecutive and random picks behave as documented, bad ranges are input errors.
#include <catch2/catch.hpp>

#include <map>
#include <set>

#include "cec/core/error.h"
#include "curricula/sequence_sampler.h"

using namespace cec::curricula;

namespace cec::curricula {
// Lets Catch print plans in failure messages.
std::ostream& operator<<(std::ostream& os, const PlannedEpisode& p) {
  return os << "(" << p.level << ", " << p.position << ")";
}
}  // namespace cec::curricula

namespace {

// Pearson chi-square statistic of observed counts against equal expected counts.
double chi_square_uniform(const std::vector<int64_t>& counts) {
  double total = 0;
  for (auto c : counts) total += static_cast<double>(c);
  const double expected = total / static_cast<double>(counts.size());
  double chi = 0;
  for (auto c : counts) chi += (c - expected) * (c - expected) / expected;
  return chi;
}

std::vector<int64_t> per_level_counts(const std::vector<PlannedEpisode>& plan, int levels) {
  std::vector<int64_t> c(levels, 0);
  for (const auto& p : plan) ++c.at(p.level);
  return c;
}

}  // namespace

TEST_CASE("C per level is uniform over [c_min, c_max] (chi-square)") {
  SamplerOptions o;
  o.c_min = 1;
  o.c_max = 5;
  SequenceSampler s({100, 100, 100}, {}, o, "test");
  cec::core::Rng rng(7);
  std::vector<std::vector<int64_t>> hist(3, std::vector<int64_t>(5, 0));
  bool levels_differ = false;
  const int n = 6000;
  for (int i = 0; i < n; ++i) {
    const auto c = per_level_counts(s.sample(rng), 3);
    for (int l = 0; l < 3; ++l) {
      REQUIRE(c[l] >= 1);
      REQUIRE(c[l] <= 5);
      ++hist[l][c[l] - 1];
    }
    levels_differ |= c[0] != c[1];
  }
  // 4 degrees of freedom: P(chi2 > 18.47) = 0.001 under uniformity.
  for (int l = 0; l < 3; ++l) CHECK(chi_square_uniform(hist[l]) < 18.47);
  CHECK(levels_differ);  // one C per level, not one per sequence
}

TEST_CASE("C is capped by the level size and stays uniform") {
  SamplerOptions o;
  o.c_min = 1;
  o.c_max = 5;
  SequenceSampler s({3, 10}, {}, o, "test");
  CHECK(s.c_range(0) == std::make_pair<int64_t, int64_t>(1, 3));
  CHECK(s.c_range(1) == std::make_pair<int64_t, int64_t>(1, 5));
  cec::core::Rng rng(3);
  std::vector<int64_t> hist(3, 0);
  for (int i = 0; i < 3000; ++i) ++hist.at(per_level_counts(s.sample(rng), 2)[0] - 1);
  CHECK(chi_square_uniform(hist) < 13.82);  // 2 dof, p = 0.001
}

TEST_CASE("shared C: one uniform C per sequence for every level") {
  SamplerOptions o;
  o.c_min = 2;
  o.c_max = 4;
  o.shared_c = true;
  SequenceSampler s({50, 6, 50}, {}, o, "test");
  cec::core::Rng rng(11);
  std::vector<int64_t> hist(3, 0);
  for (int i = 0; i < 3000; ++i) {
    const auto c = per_level_counts(s.sample(rng), 3);
    REQUIRE(c[0] == c[1]);
    REQUIRE(c[1] == c[2]);
    ++hist.at(c[0] - 2);
  }
  CHECK(chi_square_uniform(hist) < 13.82);
}

TEST_CASE("levels come in order and random picks are distinct, sorted and uniform") {
  SamplerOptions o;
  o.c_min = 1;
  o.c_max = 4;
  SequenceSampler s({8, 8, 8, 8}, {}, o, "test");
  cec::core::Rng rng(5);
  std::vector<int64_t> position_hist(8, 0);
  for (int i = 0; i < 4000; ++i) {
    const auto plan = s.sample(rng);
    for (size_t k = 1; k < plan.size(); ++k) {
      REQUIRE(plan[k].level >= plan[k - 1].level);
      if (plan[k].level == plan[k - 1].level) REQUIRE(plan[k].position > plan[k - 1].position);
    }
    std::set<int> levels;
    for (const auto& p : plan) {
      levels.insert(p.level);
      if (p.level == 0) ++position_hist[p.position];
    }
    REQUIRE(levels.size() == 4);  // every level contributes
  }
  CHECK(chi_square_uniform(position_hist) < 24.32);  // 7 dof, p = 0.001
}

TEST_CASE("consecutive picks are runs of C episodes with a uniform start") {
  SamplerOptions o;
  o.c_min = 3;
  o.c_max = 3;
  o.consecutive = true;
  SequenceSampler s({7}, {}, o, "test");
  cec::core::Rng rng(9);
  std::vector<int64_t> start_hist(5, 0);
  for (int i = 0; i < 2500; ++i) {
    const auto plan = s.sample(rng);
    REQUIRE(plan.size() == 3);
    REQUIRE(plan[1].position == plan[0].position + 1);
    REQUIRE(plan[2].position == plan[0].position + 2);
    ++start_hist.at(plan[0].position);
  }
  CHECK(chi_square_uniform(start_hist) < 18.47);
}

TEST_CASE("the same rng seed gives the same plan") {
  SamplerOptions o;
  SequenceSampler s({20, 20}, {}, o, "test");
  cec::core::Rng a(42), b(42);
  for (int i = 0; i < 50; ++i) CHECK(s.sample(a) == s.sample(b));
}

TEST_CASE("bad C ranges and small levels are input errors naming the level") {
  SamplerOptions o;
  o.c_min = 0;
  CHECK_THROWS_AS(SequenceSampler({5}, {}, o, "spec.yaml"), cec::InputError);
  o.c_min = 3;
  o.c_max = 2;
  CHECK_THROWS_AS(SequenceSampler({5}, {}, o, "spec.yaml"), cec::InputError);
  o.c_max = 5;
  CHECK_THROWS_WITH(SequenceSampler({5, 2}, {"easy", "hard"}, o, "spec.yaml"),
                    Catch::Contains("spec.yaml") && Catch::Contains("level 2 'hard'") &&
                        Catch::Contains("at least c_min = 3") && Catch::Contains("2 episodes"));
}

namespace {

// A scripted source of draws: each call must ask for the expected range and gets the given value.
struct ScriptedDraws {
  struct Draw {
    int64_t lo, hi, value;
  };
  std::vector<Draw> script;
  size_t next = 0;
  std::function<int64_t(int64_t, int64_t)> fn() {
    return [this](int64_t lo, int64_t hi) {
      REQUIRE(next < script.size());
      const Draw d = script[next++];
      CHECK(lo == d.lo);
      CHECK(hi == d.hi);
      return d.value;
    };
  }
};

std::vector<PlannedEpisode> plan_of(std::initializer_list<std::pair<int, int64_t>> items) {
  std::vector<PlannedEpisode> out;
  for (const auto& [l, p] : items) out.push_back({l, p});
  return out;
}

}  // namespace

// The release's layouts (the presets' defaults, docs/curricula.md), each against a plan worked out
// by hand from the draws it asks for.
TEST_CASE("release layouts: hand-computed plans from scripted draws") {
  SECTION("learning progress: one level, 9 consecutive picks, start drawn so the window fits") {
    SamplerOptions o;
    o.c_min = 9;
    o.c_max = 9;
    o.consecutive = true;
    SequenceSampler s({300}, {"lp"}, o, "test");
    ScriptedDraws at_end{{{9, 9, 9}, {0, 291, 291}}};
    CHECK(s.sample_with(at_end.fn()) ==
          plan_of({{0, 291}, {0, 292}, {0, 293}, {0, 294}, {0, 295}, {0, 296}, {0, 297}, {0, 298}, {0, 299}}));
    ScriptedDraws at_start{{{9, 9, 9}, {0, 291, 0}}};
    CHECK(s.sample_with(at_start.fn()) ==
          plan_of({{0, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}, {0, 6}, {0, 7}, {0, 8}}));
    CHECK(at_end.next == 2);
  }
  SECTION("task difficulty: one C for every level, C consecutive picks per level") {
    SamplerOptions o;
    o.c_min = 1;
    o.c_max = 5;
    o.shared_c = true;
    o.consecutive = true;
    SequenceSampler s({100, 100, 100}, {}, o, "test");
    ScriptedDraws d{{{1, 5, 3}, {0, 97, 97}, {0, 97, 0}, {0, 97, 50}}};
    CHECK(s.sample_with(d.fn()) ==
          plan_of({{0, 97}, {0, 98}, {0, 99}, {1, 0}, {1, 1}, {1, 2}, {2, 50}, {2, 51}, {2, 52}}));
    CHECK(d.next == 4);
  }
  SECTION("RoboMimic expertise: fresh C in [1, 4] per level, start anywhere, window cut at the end") {
    SamplerOptions o;
    o.c_min = 1;
    o.c_max = 4;
    o.consecutive = true;
    o.clip_at_end = true;
    SequenceSampler s({10, 8, 6}, {}, o, "test");
    ScriptedDraws d{{{1, 4, 4}, {0, 9, 8}, {1, 4, 1}, {0, 7, 7}, {1, 4, 3}, {0, 5, 2}}};
    CHECK(s.sample_with(d.fn()) == plan_of({{0, 8}, {0, 9}, {1, 7}, {2, 2}, {2, 3}, {2, 4}}));
    CHECK(d.next == 6);
  }
  SECTION("window stride: windows start at multiples of the stride, so they stay in one block") {
    SamplerOptions o;
    o.c_min = 3;
    o.c_max = 3;
    o.consecutive = true;
    o.window_stride = 5;  // blocks [0,5) [5,10) [10,15) [15,20) [20,22)
    SequenceSampler s({22}, {}, o, "test");
    // (22 - 3) / 5 = 3: blocks 0..3 (the short last block cannot hold a window of 3 and is not drawn).
    ScriptedDraws d{{{3, 3, 3}, {0, 3, 2}}};
    CHECK(s.sample_with(d.fn()) == plan_of({{0, 10}, {0, 11}, {0, 12}}));
    ScriptedDraws last{{{3, 3, 3}, {0, 3, 3}}};
    CHECK(s.sample_with(last.fn()) == plan_of({{0, 15}, {0, 16}, {0, 17}}));
    cec::core::Rng rng(4);
    for (int i = 0; i < 500; ++i) {
      const auto plan = s.sample(rng);
      REQUIRE(plan.size() == 3);
      REQUIRE(plan.front().position % 5 == 0);
      REQUIRE(plan.back().position / 5 == plan.front().position / 5);
    }
    o.consecutive = false;
    CHECK_THROWS_WITH(SequenceSampler({22}, {}, o, "spec.yaml"),
                      Catch::Contains("window_stride") && Catch::Contains("consecutive: true"));
    o.consecutive = true;
    o.c_max = 6;
    CHECK_THROWS_WITH(SequenceSampler({22}, {}, o, "spec.yaml"),
                      Catch::Contains("c_max") && Catch::Contains("at most window_stride = 5"));
  }
  SECTION("stage bins (the earlier layout): one random episode per stage level") {
    SamplerOptions o;
    o.c_min = 1;
    o.c_max = 1;
    SequenceSampler s({4, 4, 4}, {}, o, "test");
    ScriptedDraws d{{{1, 1, 1}, {0, 3, 2}, {1, 1, 1}, {0, 3, 0}, {1, 1, 1}, {0, 3, 3}}};
    CHECK(s.sample_with(d.fn()) == plan_of({{0, 2}, {1, 0}, {2, 3}}));
  }
  SECTION("random picks: C distinct episodes by partial Fisher-Yates, in level order") {
    SamplerOptions o;
    o.c_min = 3;
    o.c_max = 3;
    SequenceSampler s({5}, {}, o, "test");
    // idx 01234: swap(0, 4) -> 41230, swap(1, 1) -> 41230, swap(2, 4) -> 41032; first 3 sorted: 0 1 4.
    ScriptedDraws d{{{3, 3, 3}, {0, 4, 4}, {1, 4, 1}, {2, 4, 4}}};
    CHECK(s.sample_with(d.fn()) == plan_of({{0, 0}, {0, 1}, {0, 4}}));
  }
}

TEST_CASE("sample() draws through sample_with: the same plans from the same seed") {
  SamplerOptions o;
  o.c_min = 1;
  o.c_max = 4;
  o.consecutive = true;
  o.clip_at_end = true;
  SequenceSampler s({7, 3}, {}, o, "test");
  for (uint64_t seed = 0; seed < 50; ++seed) {
    cec::core::Rng a(seed), b(seed);
    const auto plan = s.sample(a);
    CHECK(plan == s.sample_with([&b](int64_t lo, int64_t hi) { return b.uniform_int(lo, hi); }));
    // Clipped windows: within the level, consecutive, at most C (<= 4) long.
    for (size_t i = 1; i < plan.size(); ++i)
      if (plan[i].level == plan[i - 1].level) CHECK(plan[i].position == plan[i - 1].position + 1);
  }
}
