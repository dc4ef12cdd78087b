// Spatial softmax: a one-hot feature map puts its keypoint on that cell's normalised coordinates.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include "models/script_writer.h"
#include "models/spatial_softmax.h"
#include "script_parity.h"

using namespace cec::models;

namespace {
double coord(int64_t i, int64_t n) { return -1.0 + 2.0 * static_cast<double>(i) / static_cast<double>(n - 1); }
}  // namespace

TEST_CASE("spatial softmax keypoints of one-hot maps land on their cells") {
  const int64_t C = 3, H = 5, W = 7;
  SpatialSoftmax ss(SpatialSoftmaxOptions(C).keypoints(0));
  const int64_t rows[C] = {0, 4, 2}, cols[C] = {6, 0, 3};
  auto f = torch::zeros({2, C, H, W});
  for (int64_t c = 0; c < C; ++c) f[0][c][rows[c]][cols[c]] = 1e4;  // image 0: one-hot maps
  const auto kp = ss->keypoints(f);
  REQUIRE(kp.sizes() == torch::IntArrayRef({2, C, 2}));
  for (int64_t c = 0; c < C; ++c) {
    REQUIRE(kp[0][c][0].item<double>() == Approx(coord(cols[c], W)).margin(1e-6));
    REQUIRE(kp[0][c][1].item<double>() == Approx(coord(rows[c], H)).margin(1e-6));
  }
  // Image 1: flat maps put every keypoint at the centre.
  REQUIRE(kp[1].abs().max().item<double>() < 1e-6);
  // forward interleaves (x, y) per keypoint.
  const auto flat = ss->forward(f);
  REQUIRE(flat.sizes() == torch::IntArrayRef({2, 2 * C}));
  REQUIRE(flat[0][2].item<double>() == Approx(coord(cols[1], W)).margin(1e-6));
  REQUIRE(flat[0][3].item<double>() == Approx(coord(rows[1], H)).margin(1e-6));
}

TEST_CASE("spatial softmax through an identity 1x1 conv and a temperature") {
  const int64_t C = 2, H = 3, W = 3;
  SpatialSoftmax ss(SpatialSoftmaxOptions(C).keypoints(C).temperature(0.5));
  {
    torch::NoGradGuard g;
    ss->conv()->weight.copy_(torch::eye(C).view({C, C, 1, 1}));
    ss->conv()->bias.zero_();
  }
  auto f = torch::zeros({1, C, H, W});
  f[0][0][2][0] = 1.0;  // a soft peak: softmax(f / 0.5) puts weight e^2 on one of 9 cells
  const double wpk = std::exp(2.0) / (std::exp(2.0) + 8.0);
  const auto kp = ss->keypoints(f);
  // The other 8 cells weigh (1 - wpk)/8 each; their x sum to +1 and their y to -1.
  REQUIRE(kp[0][0][0].item<double>() == Approx(-wpk + (1 - wpk) / 8.0).margin(1e-6));
  REQUIRE(kp[0][0][1].item<double>() == Approx(wpk - (1 - wpk) / 8.0).margin(1e-6));
  REQUIRE(ss->parameters().size() == 2);  // fixed temperature: conv weight and bias only
  SpatialSoftmax learn(SpatialSoftmaxOptions(C).keypoints(C).learnable_temperature(true));
  REQUIRE(learn->parameters().size() == 3);
}

TEST_CASE("spatial softmax: the TorchScript twin equals forward", "[export]") {
  for (int64_t keypoints : {4, 0}) {
    torch::manual_seed(3);
    SpatialSoftmax ss(SpatialSoftmaxOptions(8).keypoints(keypoints).temperature(0.5));
    script::Writer W(*ss, "ss.");
    W.line(0, "def forward(self, h: Tensor) -> Tensor:");
    spatial_softmax_script(W, ss->options(), "ss");
    W.line(1, "return f");
    auto m = cec::models_test::compile_script(*ss, "ss.", W.str());
    for (auto shape : {std::vector<int64_t>{1, 8, 5, 7}, std::vector<int64_t>{3, 8, 3, 3}}) {
      const auto h = torch::randn(shape) * 2.0;
      cec::models_test::check_parity("spatial_softmax/k" + std::to_string(keypoints), ss->forward(h),
                                     m.forward({h}).toTensor());
    }
  }
}
