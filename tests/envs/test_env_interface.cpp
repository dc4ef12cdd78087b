// One env interface for both suites: specs, continuous steps on Lift/Can equal to stepping
// ManipEnv directly, bad actions rejected with the spec in the message, the vector env's
// continuous batch, next-episode hook, finished reports and seed offsets.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "cec/core/error.h"
#include "cec/core/rng.h"
#include "envs/manip/manip_task_env.h"
#include "envs/maze/maze_env.h"
#include "envs/vector_env.h"
#include "envs/video.h"

namespace manip = cec::envs::manip;
namespace maze = cec::envs::maze;
using cec::core::DType;
using cec::envs::EpisodeConfig;
using cec::envs::FinishedEpisode;
using cec::envs::Frame;
using cec::envs::Observation;
using cec::envs::Spec;
using cec::envs::StepResult;
using cec::envs::VectorBatch;
using cec::envs::VectorEnv;
using cec::envs::VectorEnvOptions;
using cec::envs::render_frame;
using Catch::Matchers::Contains;

namespace {

manip::ManipEnvOptions lift(int horizon = 500, bool cameras = false) {
  manip::ManipEnvOptions o;
  o.task = manip::Task::Lift;
  o.horizon = horizon;
  o.cameras = cameras;
  o.image_size = 32;
  return o;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const cec::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST_CASE("env interface: specs of both suites", "[manip]") {
  maze::MazeEnvOptions mo;
  mo.task = "goal_maze";
  mo.observation = cec::envs::maze::ObservationMode::kSymbolic;
  auto maze_env = maze::make_env(mo);
  const Spec& ms = maze_env->spec();
  CHECK_FALSE(ms.action.continuous());
  CHECK(ms.action.num_actions == static_cast<int>(ms.action.names.size()));
  CHECK(ms.action.dim == 0);

  manip::ManipTaskEnv can([] {
    auto o = lift(500, true);
    o.task = manip::Task::Can;
    return o;
  }());
  const Spec& cs = can.spec();
  CHECK(cs.task == "can");
  CHECK(cs.horizon == 500);
  REQUIRE(cs.observations.size() == 6);
  const std::vector<std::pair<std::string, std::vector<int64_t>>> want = {
      {"robot0_eef_pos", {3}}, {"robot0_eef_quat", {4}}, {"robot0_gripper_qpos", {2}}, {"object", {14}},
      {"agentview_image", {3, 32, 32}}, {"robot0_eye_in_hand_image", {3, 32, 32}}};
  for (size_t i = 0; i < want.size(); ++i) {
    CHECK(cs.observations[i].key == want[i].first);
    CHECK(cs.observations[i].shape == want[i].second);
    CHECK(cs.observations[i].dtype == (i < 4 ? DType::kFloat32 : DType::kUInt8));
  }
  CHECK(cs.action.continuous());
  CHECK(cs.action.dim == 7);
  CHECK(cs.action.num_actions == 0);
  CHECK(cs.action.low == std::vector<float>(7, -1.0f));
  CHECK(cs.action.high == std::vector<float>(7, 1.0f));
  CHECK(manip::ManipTaskEnv(lift()).spec().observations[3].shape == std::vector<int64_t>{10});
}

TEST_CASE("env interface: a continuous step equals ManipEnv's own step, images are CHW", "[manip]") {
  manip::ManipTaskEnv env(lift(500, true));
  manip::ManipEnv ref(lift(500, true));
  const uint64_t seed = 42;
  const Observation& o0 = env.reset({seed});
  cec::core::Rng rng(seed);
  manip::ManipObs r0 = ref.reset(rng);
  const int cam = env.spec().field("agentview_image");
  // CHW from the reference's HWC: pixel (y, x) channel c.
  const auto& hwc = r0.images.at("agentview_image");
  for (int c = 0; c < 3; ++c)
    for (int p : {0, 517, 32 * 32 - 1}) CHECK(o0.data(cam)[c * 1024 + p] == hwc[p * 3 + c]);
  const std::vector<float> a = {0.3f, -0.2f, 0.5f, 0.0f, 0.1f, 0.0f, 1.0f};
  for (int t = 0; t < 5; ++t) {
    const StepResult s = env.step(a);
    const manip::ManipStep rs = ref.step({0.3f, -0.2f, 0.5f, 0.0f, 0.1f, 0.0f, 1.0f});
    CHECK(s.done == rs.done);
    CHECK(s.info.episode_step == t + 1);
    const int f = env.spec().field("robot0_eef_pos");
    for (int i = 0; i < 3; ++i)
      CHECK(s.obs->as<float>(f)[i] == static_cast<float>(rs.obs.low_dim.at("robot0_eef_pos")[i]));
    const int obj = env.spec().field("object");
    for (int i = 0; i < 10; ++i) CHECK(s.obs->as<float>(obj)[i] == static_cast<float>(rs.obs.low_dim.at("object")[i]));
  }
  // Out-of-bounds values are clipped (robosuite clips): 5 acts as 1.
  manip::ManipTaskEnv big(lift()), one(lift());
  big.reset({7});
  one.reset({7});
  const StepResult sb = big.step(std::vector<float>{5, 0, 0, 0, 0, 0, -3});
  const StepResult so = one.step(std::vector<float>{1, 0, 0, 0, 0, 0, -1});
  CHECK(sb.obs->fields == so.obs->fields);
}

TEST_CASE("env interface: the wrong kind, size or value of action is refused with the spec", "[manip]") {
  manip::ManipTaskEnv env(lift());
  env.reset({1});
  const std::string wrong_size = message_of([&] { env.step(std::vector<float>{0, 0, 0}); });
  CHECK_THAT(wrong_size, Contains("7 finite floats in [-1, 1]") && Contains("(dx dy dz ax ay az gripper)") &&
                             Contains("3 floats"));
  CHECK_THAT(message_of([&] { env.step(std::vector<float>{0, 0, NAN, 0, 0, 0, 0}); }), Contains("7 finite floats"));
  CHECK_THAT(message_of([&] { env.step(3); }), Contains("7 finite floats") && Contains("found 3"));
  CHECK_THROWS_AS(env.reset({1, 2.0}), cec::InputError);  // no difficulty levels

  maze::MazeEnvOptions mo;
  mo.task = "goal_maze";
  mo.observation = cec::envs::maze::ObservationMode::kSymbolic;
  auto maze_env = maze::make_env(mo);
  maze_env->reset({1});
  const std::string cont = message_of([&] { maze_env->step(std::vector<float>{0.5f}); });
  CHECK_THAT(cont, Contains("an integer in [0, ") && Contains("0=") && Contains("1 floats"));
  CHECK_THAT(message_of([&] { maze_env->step(99); }), Contains("found 99"));
}

TEST_CASE("vector env: continuous batches, the next-episode hook and finished episodes", "[manip]") {
  const int n = 3;
  VectorEnvOptions vo{n, 2, 11, 4};  // seeds of envs 4, 5, 6 of a larger set
  VectorEnv v([](int) { return std::make_unique<manip::ManipTaskEnv>(lift(4)); }, vo);
  // Env i plays i + 1 episodes, then stops.
  std::vector<int> started(n, 0);
  std::vector<std::vector<int64_t>> seen(n);
  std::vector<int> bad_seeds(n, 0);
  // Runs on the pool's threads: only per-env state here (Catch's CHECK is not thread-safe).
  v.set_episode_hook([&](int i, int64_t k, const FinishedEpisode* last, EpisodeConfig& c) {
    if (last) seen[i].push_back(last->episode);
    bad_seeds[i] += c.seed != cec::core::mix_seed(cec::core::mix_seed(11, 4 + i), k);
    if (started[i] == i + 1) return false;
    ++started[i];
    return true;
  });
  const VectorBatch& b = v.reset();
  CHECK(b.obs.at("object").sizes() == torch::IntArrayRef({n, 10}));
  CHECK(b.obs.at("object").dtype() == torch::kFloat32);
  // Row 0 equals a lone env reset with the seed of index 4.
  manip::ManipTaskEnv lone(lift(4));
  const Observation& lo = lone.reset({cec::core::mix_seed(cec::core::mix_seed(11, 4), 0)});
  CHECK(std::memcmp(b.obs.at("object")[0].data_ptr(), lo.data(3), 40) == 0);

  CHECK_THROWS_AS(v.step(torch::zeros({n}, torch::kInt64)), cec::InputError);
  CHECK_THROWS_AS(v.step(torch::zeros({n, 6})), cec::InputError);
  int finished = 0, steps = 0;
  while (v.active_count() > 0 && steps < 50) {
    v.step(torch::zeros({n, 7}));
    ++steps;
    for (const auto& f : b.finished) {
      CHECK(f.length == 4);
      CHECK(f.timeout);
      CHECK_FALSE(f.success);
      ++finished;
    }
  }
  CHECK(steps == 12);  // env 2 plays 3 episodes of 4 steps
  CHECK(finished == 1 + 2 + 3);
  CHECK(seen[2] == std::vector<int64_t>{0, 1, 2});
  CHECK(bad_seeds == std::vector<int>(n, 0));
  CHECK_FALSE(b.active.any().item<bool>());
}

TEST_CASE("video frames: the maze map beside the first-person view, Lift's agentview camera", "[manip]") {
  maze::MazeEnvOptions mo;
  mo.task = "goal_maze";
  mo.observation = cec::envs::maze::ObservationMode::kRgb;
  mo.height = 16;
  mo.width = 24;
  auto env = maze::make_env(mo);
  env->reset({3});
  const Frame f = render_frame(*env, 64);
  CHECK(f.height == 64);
  REQUIRE(f.rgb.size() == static_cast<size_t>(f.width) * f.height * 3);
  // The right-most 96 columns are the 16x24 view scaled 4x (nearest): pixel (y, x) of the frame is
  // view pixel (y / 4, x / 4), CHW in the observation.
  const uint8_t* chw = env->observation().data(0);
  for (int y : {0, 30, 63})
    for (int x : {0, 50, 95}) {
      const size_t fp = (static_cast<size_t>(y) * f.width + (f.width - 96 + x)) * 3;
      for (int c = 0; c < 3; ++c) CHECK(f.rgb[fp + c] == chw[c * 16 * 24 + (y / 4) * 24 + x / 4]);
    }
  mo.observation = cec::envs::maze::ObservationMode::kSymbolic;
  auto sym = maze::make_env(mo);
  sym->reset({3});
  CHECK(render_frame(*sym, 64).width < f.width);  // the map alone

  manip::ManipTaskEnv lift_env(lift());
  lift_env.reset({1});
  const Frame l = render_frame(lift_env, 48);
  CHECK(l.width == 48);
  CHECK(l.height == 48);
  CHECK(l.rgb.size() == 48u * 48u * 3u);
}
