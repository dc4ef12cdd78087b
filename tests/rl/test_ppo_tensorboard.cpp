// A PPO run writes TensorBoard scalars of every update beside metrics.csv (step = frames), read
// back by the tests' independent reader; tensorboard: false writes none.
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include <filesystem>
#include <map>

#include "cec/rl/ppo_learner.h"
#include "rl_fixtures.h"
#include "scratch.h"
#include "test_paths.h"
#include "tfevents_reader.h"

using namespace cec::rl;
namespace fs = std::filesystem;

namespace {

// 6 updates, not recording episodes: only the scalars are looked at.
PpoOptions tb_options() {
  auto o = cec::test::tiny_ppo_options();
  o.total_frames = 4 * 16 * 6;
  o.record = false;
  return o;
}

std::map<int64_t, float> by_step(const std::vector<std::pair<int64_t, float>>& v) {
  std::map<int64_t, float> m;
  for (const auto& [s, x] : v) m[s] = x;
  return m;
}

}  // namespace

TEST_CASE("PPO writes ppo/* TensorBoard scalars of every update at its frames", "[rl][ppo][tensorboard]") {
  const std::string dir = cec::test::fresh_dir("tests/rl_scratch", "tensorboard");
  PpoLearner learner(tb_options(), dir, "test");
  learner.run(false);
  const auto files = cec::test::tfevents_files(dir);
  REQUIRE(files.size() == 1);
  const auto& h = learner.history();
  REQUIRE(h.size() == 6);
  const auto fps = cec::test::tfevents_scalars(files, "ppo/frames_per_s");
  REQUIRE(fps.size() == h.size());
  const auto policy_loss = by_step(cec::test::tfevents_scalars(files, "ppo/policy_loss"));
  const auto value_loss = by_step(cec::test::tfevents_scalars(files, "ppo/value_loss"));
  const auto entropy = by_step(cec::test::tfevents_scalars(files, "ppo/entropy"));
  const auto success = by_step(cec::test::tfevents_scalars(files, "ppo/success_rate"));
  const auto ret = by_step(cec::test::tfevents_scalars(files, "ppo/mean_return"));
  const auto length = by_step(cec::test::tfevents_scalars(files, "ppo/mean_length"));
  const auto kl = by_step(cec::test::tfevents_scalars(files, "ppo/approx_kl"));
  const auto clip = by_step(cec::test::tfevents_scalars(files, "ppo/clip_fraction"));
  const auto difficulty = by_step(cec::test::tfevents_scalars(files, "ppo/difficulty"));
  size_t with_episodes = 0;
  for (size_t i = 0; i < h.size(); ++i) {
    INFO("update " << h[i].update);
    CHECK(fps[i].first == h[i].frames);
    CHECK(fps[i].second == static_cast<float>(h[i].fps));
    CHECK(policy_loss.at(h[i].frames) == static_cast<float>(h[i].policy_loss));
    CHECK(value_loss.at(h[i].frames) == static_cast<float>(h[i].value_loss));
    CHECK(entropy.at(h[i].frames) == static_cast<float>(h[i].entropy));
    CHECK(kl.at(h[i].frames) == static_cast<float>(h[i].approx_kl));
    CHECK(clip.at(h[i].frames) == static_cast<float>(h[i].clip_fraction));
    CHECK(difficulty.at(h[i].frames) == static_cast<float>(h[i].difficulty));
    // Updates in which no episode ended have no success or return point (metrics.csv writes 0).
    CHECK(success.count(h[i].frames) == (h[i].episodes > 0 ? 1u : 0u));
    if (h[i].episodes == 0) continue;
    ++with_episodes;
    CHECK(success.at(h[i].frames) == static_cast<float>(h[i].success_rate));
    CHECK(ret.at(h[i].frames) == static_cast<float>(h[i].mean_return));
    CHECK(length.at(h[i].frames) == static_cast<float>(h[i].mean_length));
  }
  CHECK(with_episodes > 0);
  CHECK(length.size() == with_episodes);
}

TEST_CASE("PPO with tensorboard: false writes no events file", "[rl][ppo][tensorboard]") {
  const std::string dir = cec::test::fresh_dir("tests/rl_scratch", "tensorboard_off");
  auto o = tb_options();
  o.total_frames = 4 * 16 * 2;
  o.tensorboard = false;
  PpoLearner learner(o, dir, "test");
  learner.run(false);
  CHECK(fs::exists(dir + "/metrics.csv"));
  CHECK(cec::test::tfevents_files(dir).empty());
}
