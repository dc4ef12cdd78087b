// The vectorised env against stepping the same envs one by one, with auto-reset and any thread count.
#include <catch2/catch.hpp>

#include <cstring>

#include "cec/core/error.h"
#include "cec/core/rng.h"
#include "envs/maze/maze_env.h"
#include "envs/vector_env.h"

using namespace cec::envs;

namespace {

maze::MazeEnvOptions small_options(const std::string& task) {
  maze::MazeEnvOptions o;
  o.task = task;
  o.difficulty = task == "watermaze" ? 150 : (task == "irreversible_path" ? 0.1 : 5);
  o.observation = cec::envs::maze::ObservationMode::kRgbSymbolic;
  o.height = 12;
  o.width = 16;
  o.horizon = 20;  // short, so that auto-resets happen often
  return o;
}

}  // namespace

TEST_CASE("vector env equals stepping the envs one by one, for any thread count") {
  for (const std::string task : {"goal_maze", "irreversible_path"}) {
    const int n = 4;
    const uint64_t seed = 7;
    const auto o = small_options(task);
    VectorEnv v1({[&](int) { return maze::make_env(o); }}, {n, 1, seed});
    VectorEnv v3({[&](int) { return maze::make_env(o); }}, {n, 3, seed});
    std::vector<std::unique_ptr<Env>> ref;
    std::vector<int64_t> episode(n, 0);
    for (int i = 0; i < n; ++i) ref.push_back(maze::make_env(o));
    auto ref_config = [&](int i) {
      return EpisodeConfig{cec::core::mix_seed(cec::core::mix_seed(seed, i), episode[i]++)};
    };
    const VectorBatch& b1 = v1.reset();
    const VectorBatch& b3 = v3.reset();
    for (int i = 0; i < n; ++i) {
      const Observation& o0 = ref[i]->reset(ref_config(i));
      REQUIRE(std::memcmp(b1.obs.at("rgb")[i].data_ptr(), o0.data(0), o0.fields[0].size()) == 0);
    }
    CHECK(b1.first.all().item<bool>());
    cec::core::Rng rng(1);
    int resets = 0;
    for (int t = 0; t < 60; ++t) {
      std::vector<int64_t> actions(n);
      for (auto& a : actions) a = rng.uniform_int(0, 6);
      v1.step(actions);
      v3.step(torch::tensor(actions, torch::kInt32));
      for (const auto& [name, tensor] : b1.obs) REQUIRE(torch::equal(tensor, b3.obs.at(name)));
      REQUIRE(torch::equal(b1.reward, b3.reward));
      REQUIRE(torch::equal(b1.done, b3.done));
      for (int i = 0; i < n; ++i) {
        const StepResult r = ref[i]->step(actions[i]);
        CHECK(b1.reward[i].item<float>() == r.reward);
        CHECK(b1.done[i].item<bool>() == r.done);
        CHECK(b1.success[i].item<bool>() == r.success);
        CHECK(b1.timeout[i].item<bool>() == r.info.timeout);
        CHECK(b1.first[i].item<bool>() == r.done);
        CHECK(b1.info[i].episode_step == r.info.episode_step);
        // After done, the batch already holds the first observation of the next episode.
        const Observation& o1 = r.done ? ref[i]->reset(ref_config(i)) : *r.obs;
        resets += r.done;
        CHECK(b1.episode_index[i] == episode[i] - 1);
        for (size_t f = 0; f < o1.fields.size(); ++f) {
          const auto& name = ref[i]->spec().observations[f].key;
          REQUIRE(std::memcmp(b1.obs.at(name)[i].data_ptr(), o1.data(f), o1.fields[f].size()) == 0);
        }
      }
    }
    CHECK(resets >= n);  // horizon 20 over 60 steps: every env was auto-reset
  }
}

TEST_CASE("vector env: batch shapes, dtypes and bad actions") {
  const auto o = small_options("watermaze");
  VectorEnv v({[&](int) { return maze::make_env(o); }}, {3, 2, 0});
  const VectorBatch& b = v.reset();
  CHECK(b.obs.at("rgb").sizes() == torch::IntArrayRef({3, 3, 12, 16}));
  CHECK(b.obs.at("rgb").dtype() == torch::kUInt8);
  CHECK(b.obs.at("symbolic").sizes() == torch::IntArrayRef({3, 4, 9, 9}));
  CHECK(b.reward.sizes() == torch::IntArrayRef({3}));
  CHECK(v.spec().action.num_actions == 15);
  CHECK_THROWS_AS(v.step(std::vector<int64_t>{0, 1}), cec::InputError);
  CHECK_THROWS_AS(v.step(std::vector<int64_t>{0, 1, 15}), cec::InputError);
  CHECK_THROWS_AS(v.step(torch::zeros({3}, torch::kFloat32)), cec::InputError);
  // A new difficulty takes effect at the env's next reset.
  v.set_difficulty(1, 450);
  CHECK(maze::find_maze_env(v.env(1))->difficulty() == 150);
  v.reset();
  CHECK(maze::find_maze_env(v.env(1))->difficulty() == 450);
  CHECK(maze::find_maze_env(v.env(0))->difficulty() == 150);
}
