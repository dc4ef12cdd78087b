// RoboMimic samplers on hand-made demos whose observations encode (demo, step): windows start at
// every step of every demo with length-weighted frequencies and are end-padded with the last step;
// transitions carry the next_obs, reward and done of their own step; bad inputs are input errors.
// Also the observation encoder the methods' networks share (cameras first, then raw low-dim).
#include <catch2/catch.hpp>

#include <map>
#include <set>
#include <utility>

#include "cec/baselines/algorithm.h"
#include "cec/baselines/robomimic/obs_encoder.h"
#include "cec/baselines/robomimic/sampling.h"
#include "cec/core/error.h"

using namespace cec::baselines;
using namespace cec::baselines::robomimic;

namespace {

// Demo d of length len: obs "x" [T, 2] = (100 d + t, -t), actions [T, 1] = 10 d + t,
// next_obs x = (100 d + t + 1, ...), rewards = t, dones 1 at the last step.
Trajectory demo(int64_t d, int64_t len) {
  Trajectory t;
  const auto steps = torch::arange(len, torch::kFloat32);
  t.obs["x"] = torch::stack({100.0 * d + steps, -steps}, 1);
  t.next_obs["x"] = torch::stack({100.0 * d + steps + 1, -steps - 1}, 1);
  t.actions = (10.0 * d + steps).unsqueeze(1);
  t.rewards = steps.clone();
  t.dones = torch::zeros({len});
  t.dones[len - 1] = 1.0;
  t.source = "demo" + std::to_string(d);
  return t;
}

}  // namespace

TEST_CASE("windows start at every (demo, step) pair, uniformly, and repeat the last step past the end",
          "[robomimic][robomimic_sampling]") {
  const std::vector<Trajectory> data{demo(0, 3), demo(1, 2)};
  cec::core::Rng rng(7);
  const int64_t batch = 2000, seq_len = 4;
  const auto w = sample_windows(data, batch, seq_len, rng);
  REQUIRE(w.obs.at("x").sizes() == torch::IntArrayRef({batch, seq_len, 2}));
  REQUIRE(w.actions.sizes() == torch::IntArrayRef({batch, seq_len, 1}));

  std::map<std::pair<int64_t, int64_t>, int> starts;
  const auto x = w.obs.at("x");
  for (int64_t b = 0; b < batch; ++b) {
    const int64_t code = x[b][0][0].item<int64_t>();
    const int64_t d = code / 100, s = code % 100, len = d == 0 ? 3 : 2;
    ++starts[{d, s}];
    for (int64_t t = 0; t < seq_len; ++t) {
      const int64_t step = std::min(s + t, len - 1);  // pad_seq_length: the last step repeats
      CHECK(x[b][t][0].item<double>() == Approx(100.0 * d + step));
      CHECK(x[b][t][1].item<double>() == Approx(-static_cast<double>(step)));
      CHECK(w.actions[b][t][0].item<double>() == Approx(10.0 * d + step));
    }
  }
  // 5 (demo, start) pairs, each with probability 1/5 (the 3-step demo drawn 3/5 of the time).
  REQUIRE(starts.size() == 5);
  for (const auto& [pair, n] : starts) CHECK(std::abs(n / double(batch) - 0.2) < 0.04);
}

TEST_CASE("the hand-picked window [1, 2, 2, 2] of a 3-step demo is what a start at step 1 gives",
          "[robomimic][robomimic_sampling]") {
  // With a single one-step-longer demo every start is drawn; find the start-1 window.
  const std::vector<Trajectory> data{demo(0, 3)};
  cec::core::Rng rng(3);
  const auto w = sample_windows(data, 64, 4, rng);
  bool seen = false;
  for (int64_t b = 0; b < 64; ++b) {
    if (w.obs.at("x")[b][0][0].item<int64_t>() != 1) continue;
    seen = true;
    const auto got = w.actions[b].flatten();
    CHECK(torch::equal(got, torch::tensor({1.0f, 2.0f, 2.0f, 2.0f})));
  }
  CHECK(seen);
}

TEST_CASE("transitions are uniform over steps and keep each step's next_obs, reward and done",
          "[robomimic][robomimic_sampling]") {
  const std::vector<Trajectory> data{demo(0, 3), demo(1, 2)};
  cec::core::Rng rng(11);
  const int64_t batch = 2000;
  const auto tb = sample_transitions(data, batch, rng);
  REQUIRE(tb.obs.at("x").sizes() == torch::IntArrayRef({batch, 2}));
  REQUIRE(tb.next_obs.at("x").sizes() == torch::IntArrayRef({batch, 2}));
  REQUIRE(tb.actions.sizes() == torch::IntArrayRef({batch, 1}));
  REQUIRE(tb.rewards.sizes() == torch::IntArrayRef({batch}));
  REQUIRE(tb.dones.sizes() == torch::IntArrayRef({batch}));
  std::map<int64_t, int> count;
  for (int64_t b = 0; b < batch; ++b) {
    const int64_t code = tb.obs.at("x")[b][0].item<int64_t>();
    const int64_t d = code / 100, s = code % 100, len = d == 0 ? 3 : 2;
    ++count[code];
    CHECK(tb.next_obs.at("x")[b][0].item<double>() == Approx(code + 1.0));
    CHECK(tb.actions[b][0].item<double>() == Approx(10.0 * d + s));
    CHECK(tb.rewards[b].item<double>() == Approx(static_cast<double>(s)));
    CHECK(tb.dones[b].item<double>() == (s == len - 1 ? 1.0 : 0.0));
  }
  REQUIRE(count.size() == 5);
  for (const auto& [code, n] : count) CHECK(std::abs(n / double(batch) - 0.2) < 0.04);
}

TEST_CASE("the samplers are deterministic given the generator", "[robomimic][robomimic_sampling]") {
  const std::vector<Trajectory> data{demo(0, 5), demo(1, 4), demo(2, 7)};
  cec::core::Rng a(5), b(5);
  CHECK(torch::equal(sample_windows(data, 16, 3, a).obs.at("x"), sample_windows(data, 16, 3, b).obs.at("x")));
  CHECK(torch::equal(sample_transitions(data, 16, a).obs.at("x"), sample_transitions(data, 16, b).obs.at("x")));
}

TEST_CASE("empty data, missing next_obs and malformed demos are input errors", "[robomimic][robomimic_sampling]") {
  cec::core::Rng rng(1);
  CHECK_THROWS_AS(sample_windows({}, 4, 10, rng), cec::InputError);
  CHECK_THROWS_AS(sample_transitions({}, 4, rng), cec::InputError);
  auto no_next = demo(0, 3);
  no_next.next_obs.clear();
  CHECK_THROWS_WITH(sample_transitions({no_next}, 4, rng), Catch::Contains("next_obs"));
  CHECK_NOTHROW(sample_windows({no_next}, 4, 10, rng));  // windows do not need it
  CHECK_THROWS_AS(sample_windows({demo(0, 3)}, 0, 10, rng), cec::InputError);

  const std::vector<cec::core::ObsSpec> spec{{"x", {2}, cec::core::DType::kFloat32}};
  CHECK_NOTHROW(check_data({demo(0, 3)}, spec, 1, true, "test"));
  CHECK_THROWS_WITH(check_data({demo(0, 3)}, spec, 7, false, "test"), Catch::Contains("demo0: actions"));
  CHECK_THROWS_WITH(check_data({demo(0, 3)}, {{"y", {2}, cec::core::DType::kFloat32}}, 1, false, "test"), Catch::Contains("obs['y']"));
  CHECK_THROWS_WITH(check_data({no_next}, spec, 1, true, "test"), Catch::Contains("next_obs"));
}

TEST_CASE("the encoder concatenates low-dim keys raw in sorted order over any leading dims",
          "[robomimic][robomimic_sampling]") {
  RoboObsEncoderOptions o;
  o.observations = {{"b", {2}, cec::core::DType::kFloat32}, {"a", {1}, cec::core::DType::kFloat32}};
  RoboObsEncoder enc(o);
  REQUIRE(enc->out_dim() == 3);
  ObsMap obs{{"a", torch::tensor({{1.0f}, {2.0f}})}, {"b", torch::tensor({{3.0f, 4.0f}, {5.0f, 6.0f}})},
             {"unused", torch::zeros({2, 9})}};
  CHECK(torch::equal(enc->forward(obs, nullptr), torch::tensor({{1.0f, 3.0f, 4.0f}, {2.0f, 5.0f, 6.0f}})));
  ObsMap seq{{"a", torch::ones({2, 3, 1})}, {"b", torch::zeros({2, 3, 2})}};
  CHECK(enc->forward(seq, nullptr).sizes() == torch::IntArrayRef({2, 3, 3}));
  ObsMap bad{{"a", torch::ones({2, 1})}, {"b", torch::zeros({2, 5})}};
  CHECK_THROWS_AS(enc->forward(bad, nullptr), cec::InputError);
}

TEST_CASE("the encoder puts camera features first, crops at random from rng in training and at the centre in eval",
          "[robomimic][robomimic_sampling]") {
  RoboObsEncoderOptions o;
  o.observations = {{"q", {2}, cec::core::DType::kFloat32}, {"cam", {3, 16, 16}, cec::core::DType::kUInt8}};
  o.camera.crop_height(12).crop_width(12).feature_dim(8);
  RoboObsEncoder enc(o);
  REQUIRE(enc->out_dim() == 10);
  cec::core::Rng data_rng(1);
  const ObsMap obs{{"cam", torch::randint(0, 256, {2, 3, 16, 16}, torch_generator(data_rng)).to(torch::kUInt8)},
                   {"q", torch::tensor({{0.5f, -1.0f}, {2.0f, 3.0f}})}};
  cec::core::Rng a(4), b(4);
  const auto ya = enc->forward(obs, &a), yb = enc->forward(obs, &b);
  CHECK(ya.sizes() == torch::IntArrayRef({2, 10}));
  CHECK(torch::equal(ya, yb));
  CHECK(torch::equal(ya.narrow(1, 8, 2), obs.at("q")));
  CHECK_THROWS_AS(enc->forward(obs, nullptr), cec::Error);  // random crops need a generator
  enc->eval();
  CHECK(torch::equal(enc->forward(obs, nullptr), enc->forward(obs, nullptr)));
  ObsMap floats = obs;
  floats["cam"] = obs.at("cam").to(torch::kFloat32);
  CHECK_THROWS_AS(enc->forward(floats, nullptr), cec::InputError);
}
