// The sliding-window success metric against hand-computed examples.
#include <catch2/catch.hpp>

#include "cec/eval/metrics.h"

using namespace cec::eval;

TEST_CASE("window width is a quarter of the test episodes") {
  REQUIRE(window_width(100) == 25);
  REQUIRE(window_width(50) == 12);
  REQUIRE(window_width(3) == 1);
}

TEST_CASE("max sliding-window success rate, hand-computed") {
  // Windows of 3 over 1 0 1 0 0 1 1 0: 2/3 1/3 1/3 1/3 2/3 2/3 -> 2/3.
  REQUIRE(max_window_success({1, 0, 1, 0, 0, 1, 1, 0}, 3) == Approx(2.0 / 3.0));
  // Windows of 2 over 1 0 1 1 0 0 0 1: .5 .5 1 .5 0 0 .5 -> 1.
  REQUIRE(max_window_success({1, 0, 1, 1, 0, 0, 0, 1}, 2) == Approx(1.0));
  // Window of 4 over 8 episodes with successes only at the end: 0 0 0 0 1 1 1 1 -> 1.
  REQUIRE(max_window_success({0, 0, 0, 0, 1, 1, 1, 1}, 4) == Approx(1.0));
  // Spread-out successes never fill a window: 1 0 0 0 1 0 0 0, width 4 -> 1/4.
  REQUIRE(max_window_success({1, 0, 0, 0, 1, 0, 0, 0}, 4) == Approx(0.25));
  REQUIRE(max_window_success({}, 4) == 0.0);
}

TEST_CASE("mean and population std over runs") {
  const MeanStd r = mean_std({0.2, 0.4, 0.6, 0.8});
  REQUIRE(r.mean == Approx(0.5));
  REQUIRE(r.std == Approx(std::sqrt((0.09 + 0.01 + 0.01 + 0.09) / 4)));
}
