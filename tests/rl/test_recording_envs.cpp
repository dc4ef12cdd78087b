// PPO's recording envs (cec/rl/recording_envs.h): a run rebuilt from running_state() by restore()
// (a resume) against the live run it was taken from, step by step and episode by episode, and the
// recorded episodes against a second code path: a fresh env reset with the recorded seed and fed
// the recorded actions. The end-to-end SIGKILL resume of a PPO run is in test_ppo_learner.cpp.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <map>

#include "cec/core/error.h"
#include "cec/core/rng.h"
#include "cec/rl/recording_envs.h"
#include "envs/maze/maze_env.h"

using cec::rl::EnvBatchStep;
using cec::rl::PlayedEpisode;
using cec::rl::RecordingEnvs;
using cec::rl::RunningEpisodeState;

namespace {

constexpr int kEnvs = 3;
constexpr uint64_t kSeed = 21;

cec::envs::maze::MazeEnvOptions maze_options() {
  cec::envs::maze::MazeEnvOptions o;
  o.task = "goal_maze";
  o.difficulty = 2;
  o.observation = cec::envs::maze::ObservationMode::kSymbolic;
  o.horizon = 12;
  return o;
}

RecordingEnvs make_envs() {
  return RecordingEnvs([](int) { return cec::envs::maze::make_env(maze_options(), "test"); }, kEnvs, 1, kSeed,
                       "symbolic");
}

torch::Tensor random_actions(cec::core::Rng& rng, int64_t n) {
  auto a = torch::empty({kEnvs}, torch::kInt64);
  for (int i = 0; i < kEnvs; ++i) a[i] = rng.uniform_int(0, n - 1);
  return a;
}

void require_same(const PlayedEpisode& a, const PlayedEpisode& b) {
  REQUIRE(a.env == b.env);
  REQUIRE(a.env_episode == b.env_episode);
  REQUIRE(a.seed == b.seed);
  REQUIRE(a.difficulty == b.difficulty);
  REQUIRE(a.actions == b.actions);
  REQUIRE(a.rewards == b.rewards);
  REQUIRE(a.success == b.success);
  REQUIRE(a.episode_return == b.episode_return);
  REQUIRE(a.obs.size() == b.obs.size());
  for (size_t t = 0; t < a.obs.size(); ++t) REQUIRE(torch::equal(a.obs[t], b.obs[t]));
}

// Plays the recorded actions on a fresh env reset with the recorded seed and level: the recorded
// observations are the ones each action was taken at, the rewards those the steps returned, and
// the episode ends with the last action.
void check_against_fresh_env(const PlayedEpisode& e) {
  auto env = cec::envs::maze::make_env(maze_options(), "test");
  const int f = env->spec().field("symbolic");
  const auto shape = env->spec().observations[f].shape;
  auto field = [&](const cec::envs::Observation* o) {
    return torch::from_blob(const_cast<uint8_t*>(o->data(f)), shape, torch::kUInt8).clone();
  };
  const cec::envs::Observation* obs = &env->reset({e.seed, e.difficulty});
  REQUIRE(e.obs.size() == e.actions.size());
  double ret = 0;
  for (size_t t = 0; t < e.actions.size(); ++t) {
    INFO("env " << e.env << " episode " << e.env_episode << " step " << t);
    REQUIRE(torch::equal(e.obs[t], field(obs)));
    const auto r = env->step(e.actions[t]);
    REQUIRE(e.rewards[t] == static_cast<float>(r.info.raw_reward));
    ret += r.info.raw_reward;
    REQUIRE(r.done == (t + 1 == e.actions.size()));
    if (r.done) REQUIRE(r.success == e.success);
    obs = r.obs;
  }
  REQUIRE(e.episode_return == Approx(ret));
}

}  // namespace

TEST_CASE("recording envs: a run restored from running_state() continues as the live run", "[recording_envs]") {
  RecordingEnvs live = make_envs();
  live.set_difficulty(2);
  live.start();
  const int64_t n = live.spec().action.num_actions;
  cec::core::Rng rng(5);
  std::vector<PlayedEpisode> before;
  // 17 steps with a horizon of 12: every env has finished one episode and is inside its second.
  for (int t = 0; t < 17; ++t)
    for (auto& e : live.step(random_actions(rng, n)).finished) before.push_back(std::move(e));
  REQUIRE(before.size() >= kEnvs);
  const std::vector<RunningEpisodeState> state = live.running_state();
  for (int i = 0; i < kEnvs; ++i) {
    CHECK(state[i].env_episode >= 1);
    CHECK_FALSE(state[i].actions.empty());
    CHECK(state[i].difficulty == 2);
  }

  RecordingEnvs resumed = make_envs();
  resumed.set_difficulty(2);
  resumed.restore(state);
  CHECK(torch::equal(resumed.obs(), live.obs()));
  CHECK(torch::equal(resumed.first(), live.first()));
  const auto again = resumed.running_state();
  for (int i = 0; i < kEnvs; ++i) {
    CHECK(again[i].env_episode == state[i].env_episode);
    CHECK(again[i].actions == state[i].actions);
  }

  // The same actions from here on: the same steps and the same finished episodes, including the
  // ones that were half played when the state was taken (their start comes from the replay).
  std::map<int, int> finished_per_env;
  for (int t = 0; t < 40; ++t) {
    const torch::Tensor a = random_actions(rng, n);
    EnvBatchStep x = live.step(a), y = resumed.step(a);
    INFO("step " << t);
    REQUIRE(torch::equal(x.raw_reward_n, y.raw_reward_n));
    REQUIRE(torch::equal(x.done_n, y.done_n));
    REQUIRE(torch::equal(x.success_n, y.success_n));
    REQUIRE(torch::equal(live.obs(), resumed.obs()));
    REQUIRE(torch::equal(live.first(), resumed.first()));
    REQUIRE(x.finished.size() == y.finished.size());
    for (size_t k = 0; k < x.finished.size(); ++k) {
      require_same(x.finished[k], y.finished[k]);
      check_against_fresh_env(y.finished[k]);
      ++finished_per_env[y.finished[k].env];
    }
  }
  for (int i = 0; i < kEnvs; ++i) CHECK(finished_per_env[i] >= 2);
  for (const auto& e : before) check_against_fresh_env(e);
}

TEST_CASE("recording envs: episodes are numbered per env, seeded by the vector env's rule", "[recording_envs]") {
  RecordingEnvs envs = make_envs();
  envs.set_difficulty(2);
  envs.start();
  CHECK(envs.first().all().item<bool>());
  cec::core::Rng rng(8);
  std::map<int, int64_t> next_k;
  for (int t = 0; t < 40; ++t)
    for (const auto& e : envs.step(random_actions(rng, envs.spec().action.num_actions)).finished) {
      CHECK(e.env_episode == next_k[e.env]++);
      // VectorEnv's rule: mix_seed(mix_seed(run seed, env index), episode counter).
      CHECK(e.seed == cec::core::mix_seed(cec::core::mix_seed(kSeed, static_cast<uint64_t>(e.env)),
                                          static_cast<uint64_t>(e.env_episode)));
      CHECK(e.seed == envs.episode_seed(e.env, e.env_episode));
      CHECK(e.length() <= 12);
    }
  CHECK(next_k.size() == static_cast<size_t>(kEnvs));
}

TEST_CASE("recording envs: restoring episodes that have not begun equals a fresh start", "[recording_envs]") {
  RecordingEnvs started = make_envs();
  started.set_difficulty(2);
  started.start();
  RecordingEnvs restored = make_envs();
  restored.set_difficulty(2);
  restored.restore(started.running_state());  // episode 0 of each env, no action yet
  CHECK(torch::equal(started.obs(), restored.obs()));
  CHECK(torch::equal(started.first(), restored.first()));
  CHECK(restored.first().all().item<bool>());
  cec::core::Rng rng(2);
  for (int t = 0; t < 14; ++t) {
    const torch::Tensor a = random_actions(rng, started.spec().action.num_actions);
    EnvBatchStep x = started.step(a), y = restored.step(a);
    REQUIRE(x.finished.size() == y.finished.size());
    for (size_t k = 0; k < x.finished.size(); ++k) require_same(x.finished[k], y.finished[k]);
  }

  CHECK_THROWS_AS(restored.restore(std::vector<RunningEpisodeState>(kEnvs - 1)), cec::Error);
}
