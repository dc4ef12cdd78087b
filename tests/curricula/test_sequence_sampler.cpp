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
