// Camera encoder: shapes, random crops in training (seeded, differing across draws), the centre
// crop at evaluation, and the generator requirement.
#include <catch2/catch.hpp>

#include "models/image_ops.h"
#include "models/resnet_spatial_softmax.h"

using namespace cec::models;

TEST_CASE("resnet18 trunk output size and torchvision's parameter count") {
  REQUIRE(ResNet18Impl::out_side(76) == 3);
  REQUIRE(ResNet18Impl::out_side(84) == 3);
  ResNet18 r(ResNet18Options().norm("group"));
  // torchvision's resnet18 has 11,689,512 parameters, of which the classifier holds 512*1000+1000.
  for (const auto& norm : {"batch", "group"}) {
    int64_t n = 0;
    for (const auto& p : ResNet18(ResNet18Options().norm(norm))->parameters()) n += p.numel();
    REQUIRE(n == 11689512 - 513000);
  }
  REQUIRE(r->forward(torch::zeros({1, 3, 76, 76})).sizes() == torch::IntArrayRef({1, 512, 3, 3}));
}

TEST_CASE("camera encoder maps B x T x 3x84x84 uint8 to B x T x 64, crops by mode") {
  torch::manual_seed(2);
  ResNetSpatialSoftmax enc;
  REQUIRE(enc->out_dim() == 64);
  const auto x = torch::randint(0, 256, {1, 2, 3, 84, 84}, torch::kUInt8);

  enc->train();
  REQUIRE_THROWS_WITH(enc->forward(x, nullptr), Catch::Contains("generator"));
  const auto imgs = x.view({2, 3, 84, 84});
  cec::core::Rng rng(7);
  const auto c1 = enc->crop(imgs, &rng);
  const auto c2 = enc->crop(imgs, &rng);
  REQUIRE(c1.sizes() == torch::IntArrayRef({2, 3, 76, 76}));
  REQUIRE(!torch::equal(c1, c2));

  enc->eval();
  REQUIRE(torch::equal(enc->crop(imgs, nullptr), center_crop(imgs, 76, 76)));
  REQUIRE(torch::equal(enc->crop(imgs, &rng), imgs.narrow(2, 4, 76).narrow(3, 4, 76)));
  const auto y = enc->forward(x);
  REQUIRE(y.sizes() == torch::IntArrayRef({1, 2, 64}));
  REQUIRE(torch::equal(enc->forward(x), y));

  ResNetSpatialSoftmax raw(ResNetSpatialSoftmaxOptions().feature_dim(0));
  raw->eval();
  const auto kp = raw->forward(x);
  REQUIRE(kp.sizes() == torch::IntArrayRef({1, 2, 64}));
  REQUIRE(kp.abs().max().item<double>() <= 1.0);  // keypoint coordinates
}
