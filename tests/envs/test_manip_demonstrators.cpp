// Graded scripted operators: the better ones solve both tasks reliably and faster than the worse
// ones; the recorded demos keep RoboMimic's step conventions.
#include <catch2/catch.hpp>

#include "cec/core/error.h"

#include "envs/manip/demo_recorder.h"

using namespace cec::envs::manip;

namespace {

struct Score {
  int attempts = 0, successes = 0;
  double mean_steps = 0;  // over all attempts; failures count as the full horizon
};

Score score(Task task, const std::string& skill, int attempts_per_operator) {
  ManipEnvOptions o;
  o.task = task;
  ManipEnv env(o);
  Score s;
  for (const auto& op : standard_operators()) {
    if (op.skill != skill) continue;
    for (int a = 0; a < attempts_per_operator; ++a) {
      cec::core::Rng rng(cec::core::mix_seed(42, static_cast<uint64_t>(s.attempts)));
      const DemoRecord rec = record_demo(env, op, rng, 500);
      ++s.attempts;
      s.successes += rec.success ? 1 : 0;
      s.mean_steps += static_cast<double>(rec.size());
    }
  }
  s.mean_steps /= s.attempts;
  return s;
}

}  // namespace

TEST_CASE("manip operators: six named operators, two per skill", "[manip]") {
  const auto ops = standard_operators();
  REQUIRE(ops.size() == 6);
  for (const std::string skill : {"worse", "okay", "better"}) {
    CHECK(std::count_if(ops.begin(), ops.end(), [&](const auto& o) { return o.skill == skill; }) == 2);
    CHECK(operator_by_name(skill + "_operator_1").skill == skill);
  }
  CHECK_THROWS_AS(operator_by_name("expert"), cec::InputError);
}

TEST_CASE("manip operators: better succeed >= 95% on Lift and faster than worse", "[manip]") {
  const Score better = score(Task::Lift, "better", 10), worse = score(Task::Lift, "worse", 2);
  CHECK(better.successes >= 19);  // of 20
  CHECK(better.mean_steps < 0.8 * worse.mean_steps);
}

TEST_CASE("manip operators: better succeed >= 95% on Can and faster than worse", "[manip]") {
  const Score better = score(Task::Can, "better", 10), worse = score(Task::Can, "worse", 2);
  CHECK(better.successes >= 19);  // of 20
  CHECK(better.mean_steps < 0.8 * worse.mean_steps);
}

TEST_CASE("manip demo recording: obs before each action, reward and done at the end", "[manip]") {
  ManipEnv env{ManipEnvOptions{}};
  cec::core::Rng rng(9);
  const DemoRecord rec = record_demo(env, operator_by_name("better_operator_1"), rng, 500);
  REQUIRE(rec.success);
  const size_t n = rec.size();
  CHECK(rec.obs.size() == n + 1);
  CHECK(rec.states.size() == n);
  CHECK(rec.dones.back() == 1);
  CHECK(rec.rewards.back() == 1.0);
  for (size_t t = 0; t + 1 < n; ++t) CHECK(rec.rewards[t] == 0.0);
  // Replaying the recorded actions from the first recorded state gives the recorded states.
  env.set_state(rec.states[0]);
  for (size_t t = 0; t + 1 < n; ++t) env.step(rec.actions[t]);
  const std::vector<double> last = env.state();
  for (size_t i = 1; i < last.size(); ++i) CHECK(last[i] == Approx(rec.states[n - 1][i]).margin(1e-4));
}
