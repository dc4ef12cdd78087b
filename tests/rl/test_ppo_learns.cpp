// PPO learns: on a small goal maze (symbolic view) the success rate climbs from the random
// policy's to >= 80% within a fixed frame budget (a learning test of about a minute).
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include <filesystem>

#include "cec/core/rng.h"
#include "cec/rl/ppo_learner.h"
#include "test_paths.h"

using namespace cec::rl;

namespace {

PpoOptions learn_options() {
  PpoOptions o = PpoOptions::cpu_small();
  // One room with a tight horizon: the untrained policy finds the goal in about a third of the
  // episodes, a trained one in about nine of ten (measured: 0.35 -> 0.9 within 30k frames).
  // Two rooms are beyond a test's budget: PPO did not improve on them within 250k frames (docs/ppo.md).
  o.env.difficulty = 1;
  o.env.horizon = 40;
  o.total_frames = 60000;
  o.record = false;
  o.checkpoint_every = 1000;
  o.seed = 1;
  return o;
}

// Success rate of `policy` over `episodes` fresh episodes (greedy or sampled), seeds disjoint
// from training.
double success_rate(PpoPolicy& policy, const PpoOptions& o, int episodes, bool greedy) {
  auto env_opts = o.env;
  RecordingEnvs envs([&](int) { return cec::envs::maze::make_env(env_opts, "test"); }, 16, 1, 777, "symbolic");
  envs.set_difficulty(o.env.difficulty);
  envs.start();
  cec::core::Rng rng(5);
  auto h = policy.initial_state(16);
  int done = 0, wins = 0;
  while (done < episodes) {
    auto a = policy.act(envs.obs(), h, envs.first(), greedy, &rng);
    h = a.h_nh;
    auto r = envs.step(a.actions_n);
    for (const auto& e : r.finished) done += 1, wins += e.success ? 1 : 0;
  }
  return double(wins) / done;
}

}  // namespace

TEST_CASE("PPO learns a small goal maze from the random policy's success to >= 80%", "[rl][ppo][learn]") {
  const auto o = learn_options();
  const std::string dir = std::string(CEC_BINARY_DIR) + "/tests/rl_scratch/learn";
  std::filesystem::remove_all(dir);
  PpoLearner learner(o, dir, "test");
  const double before = success_rate(learner.policy(), o, 200, false);
  learner.run(false);
  const double after = success_rate(learner.policy(), o, 200, false);
  INFO("success before " << before << ", after " << after << " (" << learner.history().back().frames << " frames)");
  CHECK(before < 0.6);
  CHECK(after >= 0.8);
}
