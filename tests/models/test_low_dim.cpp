// Low-dim pass-through: keys concatenated raw in sorted key order, as float32.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include "cec/core/error.h"
#include "models/low_dim.h"
#include "models/script_writer.h"
#include "script_parity.h"

using namespace cec::models;

TEST_CASE("low-dim keys are concatenated in sorted key order") {
  LowDimConcat ld(std::vector<cec::core::ObsSpec>{{"robot0_gripper_qpos", {2}, cec::core::DType::kFloat32},
                                         {"robot0_eef_pos", {3}, cec::core::DType::kFloat32},
                                         {"robot0_eef_quat", {4}, cec::core::DType::kFloat32}});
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

TEST_CASE("low-dim concat: the TorchScript twin equals forward", "[export]") {
  const std::vector<cec::core::ObsSpec> keys{{"robot0_gripper_qpos", {2}, cec::core::DType::kFloat32}, {"b", {3}, cec::core::DType::kFloat32}, {"a", {1}, cec::core::DType::kFloat32}};
  LowDimConcat ld(keys);
  script::Writer W;
  W.line(0, "def forward(self, obs: Dict[str, Tensor]) -> Tensor:");
  W.line(1, "feats: List[Tensor] = []");
  low_dim_script(W, 1, keys, "obs", "feats");
  W.line(1, "return torch.cat(feats, -1)");
  auto m = cec::models_test::compile_script(*ld, "", W.str());
  for (auto lead : {std::vector<int64_t>{1, 1}, std::vector<int64_t>{3, 5}}) {
    std::map<std::string, torch::Tensor> obs;
    c10::Dict<std::string, torch::Tensor> dict;
    for (const auto& k : keys) {
      auto shape = lead;
      shape.push_back(k.shape[0]);
      obs[k.key] = torch::randn(shape, torch::kFloat64);
      dict.insert(k.key, obs[k.key]);
    }
    cec::models_test::check_parity("low_dim", ld->forward(obs), m.forward({dict}).toTensor());
  }
}
