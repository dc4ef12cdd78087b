// Symbolic-view encoder: documented shapes for uint8 and float planes, the per-plane
// normalisation of the maze view, and an output that responds to the goal plane.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include "cec/core/error.h"
#include "cec/core/yaml_bind.h"
#include "models/script_writer.h"
#include "models/symbolic_encoder.h"
#include "script_parity.h"

using namespace cec::models;

TEST_CASE("symbolic encoder maps B x T x C x S x S to B x T x out_dim") {
  SymbolicEncoder enc(SymbolicEncoderOptions().in_shape({6, 9, 9}).view(cec::models::PlaneView::kRaw));
  const auto x = torch::randint(0, 2, {2, 4, 6, 9, 9}, torch::kUInt8);
  const auto y = enc->forward(x);
  REQUIRE(y.sizes() == torch::IntArrayRef({2, 4, 256}));
  REQUIRE(torch::allclose(enc->forward(x.to(torch::kFloat)), y));
  SymbolicEncoder small(SymbolicEncoderOptions().in_shape({3, 5, 5}).channels({4}).out_dim(16).view(cec::models::PlaneView::kRaw));
  REQUIRE(small->forward(torch::zeros({7, 3, 5, 5})).sizes() == torch::IntArrayRef({7, 16}));
  REQUIRE_THROWS_AS(small->forward(torch::zeros({7, 3, 5, 6})), cec::InputError);
}

TEST_CASE("the maze view's planes reach the convs at O(1): solid, region / 16, goal, (level - 128) / 4") {
  SymbolicEncoder enc(SymbolicEncoderOptions().in_shape({4, 9, 9}));
  auto x = torch::zeros({1, 4, 9, 9}, torch::kUInt8);
  x[0][0][1][2] = 1;    // solid
  x[0][1][3][3] = 16;   // region id 16
  x[0][1][3][4] = 4;    // region id 4
  x[0][2][0][4] = 1;    // goal
  x[0][3].fill_(128);   // same level as the agent ...
  x[0][3][5][5] = 132;  // ... one cell 4 levels up
  x[0][3][6][5] = 126;  // ... one 2 levels down
  const auto h = enc->normalise(x);
  CHECK(h[0][0][1][2].item<float>() == 1.0f);
  CHECK(h[0][1][3][3].item<float>() == 1.0f);
  CHECK(h[0][1][3][4].item<float>() == 0.25f);
  CHECK(h[0][2][0][4].item<float>() == 1.0f);
  CHECK(h[0][3][0][0].item<float>() == 0.0f);  // a flat maze's level plane is all zeros
  CHECK(h[0][3][5][5].item<float>() == 1.0f);
  CHECK(h[0][3][6][5].item<float>() == -0.5f);
  CHECK(h.abs().max().item<float>() <= 1.0f);

  // A plane count the maze view does not have names the key; an unknown view is refused where
  // the config is read, listing the views.
  REQUIRE_THROWS_WITH(SymbolicEncoder(SymbolicEncoderOptions().in_shape({6, 9, 9})),
                      Catch::Contains("symbolic.view") && Catch::Contains("6 planes"));
  SymbolicEncoderOptions read;
  REQUIRE_THROWS_WITH(cec::config::from_yaml(YAML::Load("view: rgb\n"), read, "policy.symbolic", "cfg.yaml"),
                      Catch::Contains("cfg.yaml") && Catch::Contains("'policy.symbolic.view'") &&
                          Catch::Contains("one of: maze, raw") && Catch::Contains("rgb"));
  cec::config::from_yaml(YAML::Load("view: raw\n"), read, "policy.symbolic", "cfg.yaml");
  CHECK(read.view() == cec::models::PlaneView::kRaw);
  CHECK(cec::config::to_yaml(read)["view"].as<std::string>() == "raw");
}

TEST_CASE("the encoder's output responds to the goal plane as much as to the walls") {
  // With the raw level plane (128 everywhere) the first conv's response was dominated by a
  // constant 128 input, and one goal cell moved the output by well under 1% (issue 20). After the
  // normalisation, toggling the goal cell changes the output by a share of its norm comparable to
  // toggling one wall cell.
  torch::manual_seed(5);
  SymbolicEncoder enc(SymbolicEncoderOptions().in_shape({4, 9, 9}).channels({16, 32}).out_dim(64));
  auto base = torch::zeros({64, 4, 9, 9}, torch::kUInt8);
  base.select(1, 0).copy_(torch::randint(0, 2, {64, 9, 9}, torch::kUInt8));
  base.select(1, 1).copy_(torch::randint(1, 6, {64, 9, 9}, torch::kUInt8));
  base.select(1, 3).fill_(128);
  auto with_goal = base.clone();
  with_goal.select(1, 2).select(1, 2).select(1, 4).fill_(1);
  auto with_wall = base.clone();
  with_wall.select(1, 0).select(1, 2).select(1, 4).bitwise_xor_(1);
  const auto y = enc->forward(base);
  const double goal = (enc->forward(with_goal) - y).norm().item<double>() / y.norm().item<double>();
  const double wall = (enc->forward(with_wall) - y).norm().item<double>() / y.norm().item<double>();
  INFO("goal " << goal << " wall " << wall);
  CHECK(goal > 0.02);
  CHECK(goal > 0.3 * wall);
  // The same network fed raw planes (the old behaviour) barely sees the goal.
  SymbolicEncoder raw(SymbolicEncoderOptions().in_shape({4, 9, 9}).channels({16, 32}).out_dim(64).view(cec::models::PlaneView::kRaw));
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < raw->parameters().size(); ++i) raw->parameters()[i].copy_(enc->parameters()[i]);
  const auto yr = raw->forward(base);
  const double goal_raw = (raw->forward(with_goal) - yr).norm().item<double>() / yr.norm().item<double>();
  INFO("raw goal " << goal_raw);
  CHECK(goal_raw < 0.25 * goal);
}

TEST_CASE("symbolic encoder: the TorchScript twin equals forward", "[export]") {
  struct Case {
    std::vector<int64_t> shape;
    cec::models::PlaneView view;
    bool uint8;
  };
  using cec::models::PlaneView;
  const Case cases[] = {{{4, 9, 9}, PlaneView::kMaze, true}, {{3, 7, 5}, PlaneView::kRaw, false}, {{4, 5, 5}, PlaneView::kMaze, false}};
  for (const auto& c : cases) {
    torch::manual_seed(2);
    SymbolicEncoder enc(SymbolicEncoderOptions().in_shape(c.shape).channels({6, 8}).out_dim(10).view(c.view));
    script::Writer W(*enc, "enc.");
    W.line(0, "def forward(self, x: Tensor) -> Tensor:");
    symbolic_encoder_script(W, enc->options(), "enc");
    auto m = cec::models_test::compile_script(*enc, "enc.", W.str());
    for (int64_t n : {1, 4}) {
      std::vector<int64_t> shape{n};
      shape.insert(shape.end(), c.shape.begin(), c.shape.end());
      const auto x = c.uint8 ? torch::randint(0, 256, shape, torch::kUInt8) : torch::rand(shape) * 3.0;
      cec::models_test::check_parity(std::string("symbolic_encoder/") + cec::core::enum_name(c.view), enc->forward(x), m.forward({x}).toTensor());
    }
  }
}
