// Results over training seeds against hand-computed values: the t quantiles of a printed table,
// the interval of three seeds worked out by hand, paired differences, success by part of a run.
#include <catch2/catch.hpp>

#include <fstream>

#include "cec/core/error.h"
#include "cec/eval/seed_stats.h"
#include "scratch.h"

using namespace cec::eval;

TEST_CASE("t quantiles (0.975) match the printed table, and the expansion beyond it") {
  // Values of a standard t table (two-sided 95%).
  CHECK(t_quantile_975(1) == Approx(12.706).margin(5e-4));
  CHECK(t_quantile_975(2) == Approx(4.303).margin(5e-4));
  CHECK(t_quantile_975(4) == Approx(2.776).margin(5e-4));
  CHECK(t_quantile_975(19) == Approx(2.093).margin(5e-4));
  CHECK(t_quantile_975(40) == Approx(2.021).margin(1e-3));
  CHECK(t_quantile_975(60) == Approx(2.000).margin(1e-3));
  CHECK(t_quantile_975(120) == Approx(1.980).margin(1e-3));
  CHECK(t_quantile_975(100000) == Approx(1.960).margin(1e-3));
  // The expansion joins the table at 30 (2.042).
  CHECK(std::abs(t_quantile_975(31) - 2.0395) < 1e-3);
}

TEST_CASE("interval over seeds: three seeds by hand") {
  // 0.5, 0.6, 0.7: mean 0.6, sample sd 0.1, half width 4.3027 * 0.1 / sqrt(3) = 0.248417.
  const SeedInterval s = interval_over_seeds({0.5, 0.6, 0.7});
  CHECK(s.n == 3);
  CHECK(s.mean == Approx(0.6));
  CHECK(s.lo == Approx(0.6 - 0.248417).epsilon(1e-5));
  CHECK(s.hi == Approx(0.6 + 0.248417).epsilon(1e-5));
  CHECK(format_interval_pct(s) == "60.0 [35.2, 84.8]");
  // One seed: no interval.
  const SeedInterval one = interval_over_seeds({0.25});
  CHECK(one.n == 1);
  CHECK(one.lo == one.hi);
  CHECK(format_interval_pct(one) == "25.0");
  CHECK(interval_over_seeds({}).n == 0);
}

TEST_CASE("paired differences subtract seed by seed") {
  // a - b = 0.1, 0.3, 0.2: mean 0.2, sd 0.1: the same interval as above shifted; unpaired the
  // spread of a and b themselves (0.3 each) would make it three times wider.
  const SeedInterval d = paired_difference({0.4, 0.9, 0.6}, {0.3, 0.6, 0.4}, "test");
  CHECK(d.mean == Approx(0.2));
  CHECK(d.half_width() == Approx(0.248417).epsilon(1e-5));
  CHECK(format_interval_pct(d, true) == "+20.0 [-4.8, 44.8]");
  CHECK_THROWS_AS(paired_difference({0.1, 0.2}, {0.1}, "test"), cec::InputError);
}

TEST_CASE("success by part of the test run from episodes.csv") {
  const std::string path = cec::test::fresh_path("eval", "seed_stats/episodes.csv");
  std::ofstream(path) << "run,level,difficulty,episode,test,return,success,length\n"
                         // run 0: one lower-level episode (not scored), then 4 test episodes 0 0 1 1
                         "0,0,2,0,0,10,1,5\n0,1,4,1,1,0,0,60\n0,1,4,2,1,0,0,60\n0,1,4,3,1,10,1,9\n0,1,4,4,1,10,1,8\n"
                         // run 1: 4 test episodes 1 0 1 1
                         "1,0,4,0,1,10,1,5\n1,0,4,1,1,0,0,60\n1,0,4,2,1,10,1,9\n1,0,4,3,1,10,1,8\n";
  // Halves: run 0 (0 0 | 1 1), run 1 (1 0 | 1 1): first half 1/4, second half 4/4.
  const auto halves = success_by_part(path, 2);
  REQUIRE(halves.size() == 2);
  CHECK(halves[0] == Approx(0.25));
  CHECK(halves[1] == Approx(1.0));
  // Quarters: (0,1) (0,0) (1,1) (1,1) -> 0.5 0 1 1.
  const auto quarters = success_by_part(path, 4);
  CHECK(quarters == std::vector<double>{0.5, 0.0, 1.0, 1.0});
  std::ofstream(path) << "run,level\n";
  CHECK_THROWS_AS(success_by_part(path, 2), cec::InputError);
  CHECK_THROWS_AS(success_by_part(path + ".missing", 2), cec::InputError);
}
