// The learning-rate schedule against the closed-form warm-up + cosine formula, for both presets.
#include <catch2/catch.hpp>

#include <cmath>

#include "cec/train/schedule.h"

using cec::train::learning_rate;
using cec::train::TrainerOptions;

namespace {
// The formula written out independently: linear from a to b over W steps, then half a cosine
// period from b down to m over the remaining T - W steps, m afterwards.
double closed_form(double a, double b, double m, double W, double T, double s) {
  if (s < W) return a + (b - a) * (s / W);
  if (s >= T) return m;
  const double theta = M_PI * (s - W) / (T - W);
  return m + (b - m) * (std::cos(theta) + 1.0) / 2.0;
}
}  // namespace

TEST_CASE("maze preset: warm-up from 1e-5 to 5e-4 over 1000 steps, cosine to 1e-5 at 100k") {
  const TrainerOptions o = TrainerOptions::maze();
  REQUIRE(o.lr == 5e-4);
  REQUIRE(o.warmup_steps == 1000);
  REQUIRE(o.total_steps == 100000);
  for (int64_t s : {0, 1, 250, 500, 999, 1000, 1001, 25000, 50500, 75000, 99999, 100000, 150000}) {
    INFO("step " << s);
    REQUIRE(learning_rate(o, s) == Approx(closed_form(1e-5, 5e-4, 1e-5, 1000, 100000, s)).epsilon(1e-12));
  }
  // Landmarks that need no formula: start, peak, midpoint of the cosine, floor.
  REQUIRE(learning_rate(o, 0) == Approx(1e-5));
  REQUIRE(learning_rate(o, 500) == Approx((1e-5 + 5e-4) / 2));
  REQUIRE(learning_rate(o, 1000) == Approx(5e-4));
  REQUIRE(learning_rate(o, 1000 + 99000 / 2) == Approx((5e-4 + 1e-5) / 2));
  REQUIRE(learning_rate(o, 100000) == Approx(1e-5));
  REQUIRE(learning_rate(o, 10'000'000) == Approx(1e-5));
}

TEST_CASE("manip preset: no warm-up, cosine from 1e-4 to 1e-5 over 20k steps") {
  const TrainerOptions o = TrainerOptions::manip();
  REQUIRE(o.warmup_steps == 0);
  REQUIRE(learning_rate(o, 0) == Approx(1e-4));
  for (int64_t s : {0, 1, 5000, 10000, 19999, 20000, 30000}) {
    INFO("step " << s);
    REQUIRE(learning_rate(o, s) == Approx(closed_form(1e-4, 1e-4, 1e-5, 0, 20000, s)).epsilon(1e-12));
  }
  REQUIRE(learning_rate(o, 10000) == Approx(5.5e-5));
}

TEST_CASE("the schedule is monotone: rising through the warm-up, falling through the cosine") {
  TrainerOptions o;
  o.warmup_steps = 10;
  o.total_steps = 50;
  for (int64_t s = 1; s < 10; ++s) REQUIRE(learning_rate(o, s) > learning_rate(o, s - 1));
  for (int64_t s = 11; s <= 50; ++s) REQUIRE(learning_rate(o, s) < learning_rate(o, s - 1));
}
