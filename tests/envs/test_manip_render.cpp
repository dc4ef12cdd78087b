// Off-screen camera images: both cameras give 84x84 RGB, agentview is stored upright (table near
// the bottom), the two cameras see different things, the observation equals a direct render of
// the same state, and an unknown camera is refused (videos: tests/eval/test_manip_eval.cpp).
#include <catch2/catch.hpp>

#include "envs/manip/manip_env.h"

using namespace cec::envs::manip;

namespace {

Eigen::Vector3d mean_rgb(const std::vector<uint8_t>& img, int size, int row0, int row1) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int y = row0; y < row1; ++y)
    for (int x = 0; x < size; ++x)
      for (int c = 0; c < 3; ++c) s(c) += img[(static_cast<size_t>(y) * size + x) * 3 + c];
  return s / ((row1 - row0) * size);
}

}  // namespace

TEST_CASE("manip render: 84x84 images of both cameras, stored upright", "[manip]") {
  ManipEnvOptions o;
  o.cameras = true;
  ManipEnv env(o);
  cec::core::Rng rng(1);
  const ManipObs obs = env.reset(rng);
  REQUIRE(obs.images.size() == 2);
  const auto& agent = obs.images.at("agentview_image");
  const auto& hand = obs.images.at("robot0_eye_in_hand_image");
  REQUIRE(agent.size() == 84u * 84u * 3u);
  REQUIRE(hand.size() == 84u * 84u * 3u);
  // agentview looks down at the table (brown: red > blue) from the front; the top of the image
  // is the floor and robot beyond it (grey-blue). Flipped rows would put the table on top.
  const Eigen::Vector3d bottom = mean_rgb(agent, 84, 76, 84), top = mean_rgb(agent, 84, 0, 8);
  CHECK(bottom(0) > bottom(2) + 25);
  CHECK(top(2) >= top(0));
  CHECK(agent != hand);
  // The rendered observation equals a direct render of the same state.
  CHECK(env.render("agentview", 84, 84) == agent);
  CHECK_THROWS(env.render("no_such_camera", 84, 84));
}
