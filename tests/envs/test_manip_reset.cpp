// Resets leave the object at rest: one control step with a zero action (arm holding its pose,
// gripper open) moves the object by no more than its settling (0.5 mm drop + ~0.7 mm of soft
// contact), whatever the reset seed and the previous episode. Placed in exact contact, seed 364
// rose 5 mm and other cubes were thrown 12 cm ("successes" of one step in `cec collect demos`).
#include <catch2/catch.hpp>

#include <cmath>

#include "cec/core/rng.h"
#include "envs/manip/manip_env.h"

using namespace cec::envs::manip;

TEST_CASE("a reset leaves the object at rest under a zero action", "[manip][reset]") {
  for (Task task : {Task::Lift, Task::Can}) {
    ManipEnvOptions o;
    o.task = task;
    ManipEnv env(o);
    double worst = 0;
    uint64_t worst_seed = 0;
    for (uint64_t seed = 0; seed < 400; ++seed) {
      cec::core::Rng rng(seed);
      const ManipObs before = env.reset(rng);
      Action zero{};
      const ManipStep s = env.step(zero);
      const auto& a = before.low_dim.at("object");
      const auto& b = s.obs.low_dim.at("object");
      const double moved = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                     (a[2] - b[2]) * (a[2] - b[2]));
      if (moved > worst) worst = moved, worst_seed = seed;
      // Random actions for a while, so that the next reset starts from a disturbed scene.
      for (int t = 0; t < 5; ++t) {
        Action act;
        for (int j = 0; j < 7; ++j) act[j] = 2.0 * rng.uniform() - 1.0;
        env.step(act);
      }
    }
    INFO("task " << (task == Task::Lift ? "lift" : "can") << ": worst first-step displacement " << worst
                 << " m at seed " << worst_seed);
    CHECK(worst < 2e-3);
  }
}

