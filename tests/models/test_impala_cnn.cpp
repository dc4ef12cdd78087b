// IMPALA CNN: documented shapes, uint8 input scaled by 1/255, B*T flattening.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include "cec/core/error.h"
#include "models/impala_cnn.h"
#include "models/script_writer.h"
#include "script_parity.h"

using namespace cec::models;

TEST_CASE("impala cnn maps B x T x 3x72x96 uint8 to B x T x 256") {
  torch::manual_seed(0);
  ImpalaCnn cnn;
  REQUIRE(cnn->trunk_shape() == std::vector<int64_t>{32, 9, 12});
  const auto x = torch::randint(0, 256, {2, 3, 3, 72, 96}, torch::kUInt8);
  const auto y = cnn->forward(x);
  REQUIRE(y.sizes() == torch::IntArrayRef({2, 3, 256}));
  REQUIRE((y >= 0).all().item<bool>());  // dense layer ends with ReLU
  // uint8 is scaled by 1/255: the same images as floats in [0, 1] give the same features.
  const auto yf = cnn->forward(x.to(torch::kFloat) / 255.0);
  REQUIRE(torch::allclose(y, yf, 1e-5, 1e-6));
  // Each step is encoded on its own: step (1, 2) alone gives the same row, up to float32 rounding:
  // the convolution kernels chosen for a batch of 1 and of 6 differ per CPU (an AMD EPYC without
  // AVX-512: 1.9e-6 absolute on features up to 4.5, over the former 1e-6 floor near zero); a row
  // mix-up would differ by O(1).
  const auto one = cnn->forward(x[1][2].unsqueeze(0));
  INFO("max abs diff " << (one[0] - y[1][2]).abs().max().item<float>() << ", max value "
                       << y[1][2].abs().max().item<float>());
  REQUIRE(torch::allclose(one[0], y[1][2], 1e-4, 1e-5));
  REQUIRE_FALSE(torch::allclose(one[0], y[1][1], 1e-2, 1e-3));
  REQUIRE_THROWS_AS(cnn->forward(torch::zeros({1, 1, 3, 64, 64}, torch::kUInt8)), cec::InputError);
}

TEST_CASE("impala cnn with other channels and blocks") {
  ImpalaCnn cnn(ImpalaCnnOptions().in_shape({3, 20, 30}).channels({8, 16}).blocks(2).out_dim(32));
  REQUIRE(cnn->trunk_shape() == std::vector<int64_t>{16, 5, 8});
  REQUIRE(cnn->forward(torch::zeros({4, 3, 20, 30}, torch::kUInt8)).sizes() == torch::IntArrayRef({4, 32}));
}

TEST_CASE("impala cnn layer layout: parameter count of conv, one residual block per stack, dense") {
  ImpalaCnn cnn;
  int64_t n = 0;
  for (const auto& p : cnn->parameters()) n += p.numel();
  auto conv = [](int64_t in, int64_t out) { return in * out * 9 + out; };
  const int64_t stacks = conv(3, 16) + 2 * conv(16, 16) + conv(16, 32) + 2 * conv(32, 32) + conv(32, 32) + 2 * conv(32, 32);
  const int64_t dense = 32 * 9 * 12 * 256 + 256;
  REQUIRE(n == stacks + dense);
}

TEST_CASE("impala cnn: the TorchScript twin equals forward", "[export]") {
  struct Case {
    std::vector<int64_t> shape, channels;
    int64_t blocks;
    bool uint8;
  };
  const Case cases[] = {{{3, 20, 24}, {4, 8}, 1, true}, {{3, 13, 17}, {4, 6, 8}, 2, false}, {{1, 9, 9}, {5}, 0, true}};
  for (const auto& c : cases) {
    torch::manual_seed(1);
    ImpalaCnn cnn(ImpalaCnnOptions().in_shape(c.shape).channels(c.channels).blocks(c.blocks).out_dim(12));
    script::Writer W(*cnn, "cnn.");
    W.line(0, "def forward(self, x: Tensor) -> Tensor:");
    impala_cnn_script(W, cnn->options(), "cnn", c.uint8);
    auto m = cec::models_test::compile_script(*cnn, "cnn.", W.str());
    for (int64_t n : {1, 3}) {
      std::vector<int64_t> shape{n};
      shape.insert(shape.end(), c.shape.begin(), c.shape.end());
      const auto x = c.uint8 ? torch::randint(0, 256, shape, torch::kUInt8) : torch::rand(shape);
      cec::models_test::check_parity("impala_cnn", cnn->forward(x), m.forward({x}).toTensor());
    }
  }
}
