// Low-dim pass-through: keys concatenated raw in sorted key order, as float32.
#include <catch2/catch.hpp>

#include "cec/core/error.h"
#include "models/low_dim.h"

using namespace cec::models;

TEST_CASE("low-dim keys are concatenated in sorted key order") {
  LowDimConcat ld(std::vector<ObsKeySpec>{{"robot0_gripper_qpos", {2}, "float32"},
                                         {"robot0_eef_pos", {3}, "float32"},
                                         {"robot0_eef_quat", {4}, "float32"}});
  REQUIRE(ld->out_dim() == 9);
  std::map<std::string, torch::Tensor> obs{{"robot0_gripper_qpos", torch::randn({2, 3, 2})},
                                           {"robot0_eef_pos", torch::randn({2, 3, 3}, torch::kDouble)},
                                           {"robot0_eef_quat", torch::randn({2, 3, 4})},
                                           {"object", torch::randn({2, 3, 10})}};
  const auto y = ld->forward(obs);
  REQUIRE(y.scalar_type() == torch::kFloat);
  REQUIRE(y.sizes() == torch::IntArrayRef({2, 3, 9}));
  // eef_pos < eef_quat < gripper_qpos as strings.
  REQUIRE(torch::equal(y.narrow(-1, 0, 3), obs["robot0_eef_pos"].to(torch::kFloat)));
  REQUIRE(torch::equal(y.narrow(-1, 3, 4), obs["robot0_eef_quat"]));
  REQUIRE(torch::equal(y.narrow(-1, 7, 2), obs["robot0_gripper_qpos"]));
  obs.erase("robot0_eef_quat");
  REQUIRE_THROWS_WITH(ld->forward(obs), Catch::Contains("robot0_eef_quat"));
}
