// Crops: training crops are random windows of the image that differ across draws and replay from
// the same seed; the evaluation crop is the centre window.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <set>

#include "models/image_ops.h"
#include "models/script_writer.h"
#include "script_parity.h"

using namespace cec::models;

namespace {
// The (row, col) offset at which `crop` sits inside `img` ([C, H, W]), or (-1, -1).
std::pair<int64_t, int64_t> find_window(const torch::Tensor& img, const torch::Tensor& crop) {
  const int64_t h = crop.size(1), w = crop.size(2);
  for (int64_t y = 0; y + h <= img.size(1); ++y)
    for (int64_t x = 0; x + w <= img.size(2); ++x)
      if (torch::equal(img.narrow(1, y, h).narrow(2, x, w), crop)) return {y, x};
  return {-1, -1};
}
}  // namespace

TEST_CASE("random crop: windows of the input, different across draws, seeded") {
  // Distinct pixel values so that a window identifies its offset.
  const auto imgs = torch::arange(4 * 3 * 12 * 12, torch::kFloat).view({4, 3, 12, 12});
  cec::core::Rng rng(21);
  const auto a = random_crop(imgs, 8, 8, rng);
  const auto b = random_crop(imgs, 8, 8, rng);
  REQUIRE(a.sizes() == torch::IntArrayRef({4, 3, 8, 8}));
  REQUIRE(!torch::equal(a, b));
  std::set<std::pair<int64_t, int64_t>> offsets;
  for (int64_t n = 0; n < 4; ++n) {
    for (const auto& c : {a[n], b[n]}) {
      const auto off = find_window(imgs[n], c);
      REQUIRE(off.first >= 0);
      offsets.insert(off);
    }
  }
  REQUIRE(offsets.size() > 1);
  cec::core::Rng replay(21);
  REQUIRE(torch::equal(random_crop(imgs, 8, 8, replay), a));
  // Works on uint8 images as stored.
  cec::core::Rng r2(1);
  REQUIRE(random_crop(imgs.to(torch::kUInt8), 8, 8, r2).scalar_type() == torch::kUInt8);
}

TEST_CASE("random crop reaches every offset, centre crop is the centre") {
  const auto imgs = torch::arange(200 * 1 * 6 * 6, torch::kFloat).view({200, 1, 6, 6});
  cec::core::Rng rng(3);
  const auto a = random_crop(imgs, 4, 4, rng);
  std::set<std::pair<int64_t, int64_t>> offsets;
  for (int64_t n = 0; n < 200; ++n) offsets.insert(find_window(imgs[n], a[n]));
  REQUIRE(offsets.size() == 9);  // 3 x 3 placements, each drawn at least once

  const auto big = torch::arange(2 * 3 * 84 * 84, torch::kFloat).view({2, 3, 84, 84});
  const auto c = center_crop(big, 76, 76);
  REQUIRE(c.sizes() == torch::IntArrayRef({2, 3, 76, 76}));
  REQUIRE(find_window(big[1], c[1]) == std::make_pair<int64_t, int64_t>(4, 4));
}

TEST_CASE("to_unit_float scales uint8 by 1/255") {
  const auto x = torch::tensor({0, 51, 255}, torch::kUInt8);
  const auto y = to_unit_float(x);
  REQUIRE(y.scalar_type() == torch::kFloat);
  REQUIRE(y[1].item<double>() == Approx(0.2));
  REQUIRE(y[2].item<double>() == Approx(1.0));
}

TEST_CASE("centre crop and unit-float conversion: the TorchScript twins equal the native ops", "[export]") {
  torch::nn::Module none;
  for (bool uint8 : {true, false}) {
    for (auto crop : std::vector<std::pair<int64_t, int64_t>>{{4, 6}, {9, 11}, {1, 1}}) {
      script::Writer W;
      W.line(0, "def forward(self, x: Tensor) -> Tensor:");
      center_crop_script(W, 1, "x", 9, 11, crop.first, crop.second);
      W.line(1, "return " + to_unit_float_script("x", uint8));
      auto m = cec::models_test::compile_script(none, "", W.str());
      const auto x = uint8 ? torch::randint(0, 256, {2, 3, 9, 11}, torch::kUInt8) : torch::rand({2, 3, 9, 11});
      cec::models_test::check_parity("center_crop+to_unit_float/" + std::string(uint8 ? "uint8" : "float"),
                                     to_unit_float(center_crop(x, crop.first, crop.second)), m.forward({x}).toTensor());
    }
  }
}
