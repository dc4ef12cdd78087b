// Camera encoder: shapes, random crops in training (seeded, differing across draws), the centre
// crop at evaluation, and the generator requirement.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include "models/image_ops.h"
#include "models/resnet_spatial_softmax.h"
#include "models/script_writer.h"
#include "script_parity.h"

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

namespace {
// BatchNorm statistics and affine parameters away from the identity, so eval-mode norms are tested.
void randomise_norms(torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  for (auto& b : module.named_buffers()) {
    if (b.key().find("running_mean") != std::string::npos) b.value().uniform_(-0.2, 0.2);
    if (b.key().find("running_var") != std::string::npos) b.value().uniform_(0.5, 1.5);
  }
  for (auto& p : module.named_parameters())
    if (p.key().find("bn") != std::string::npos) p.value().uniform_(0.5, 1.5);
}
}  // namespace

TEST_CASE("resnet18: the TorchScript twin equals forward in eval mode", "[export]") {
  for (const std::string norm : {"batch", "group"}) {
    torch::manual_seed(4);
    ResNet18 trunk(ResNet18Options().norm(norm));
    randomise_norms(*trunk);
    trunk->eval();
    script::Writer W(*trunk, "trunk.");
    W.line(0, "def forward(self, x: Tensor) -> Tensor:");
    W.line(1, "h = x");
    resnet18_script(W, trunk->options(), "trunk");
    W.line(1, "return h");
    auto m = cec::models_test::compile_script(*trunk, "trunk.", W.str());
    for (auto shape : {std::vector<int64_t>{1, 3, 64, 48}, std::vector<int64_t>{2, 3, 20, 24}}) {
      const auto x = torch::rand(shape);
      cec::models_test::check_parity("resnet18/" + norm, trunk->forward(x), m.forward({x}).toTensor());
    }
  }
}

TEST_CASE("resnet + spatial softmax: the TorchScript twin equals forward in eval mode", "[export]") {
  struct Case {
    std::string norm;
    int64_t crop, feature_dim;
    bool uint8;
  };
  const Case cases[] = {{"batch", 20, 16, true}, {"group", 0, 0, true}, {"group", 17, 16, false}};
  for (const auto& c : cases) {
    torch::manual_seed(5);
    ResNetSpatialSoftmaxOptions o;
    o.in_shape({3, 24, 24}).crop_height(c.crop).crop_width(c.crop).feature_dim(c.feature_dim);
    o.resnet().norm(c.norm);
    o.spatial_softmax().keypoints(8);
    ResNetSpatialSoftmax enc(o);
    randomise_norms(*enc);
    enc->eval();
    script::Writer W(*enc, "cam.");
    W.line(0, "def forward(self, x: Tensor) -> Tensor:");
    resnet_spatial_softmax_script(W, enc->options(), "cam", c.uint8);
    auto m = cec::models_test::compile_script(*enc, "cam.", W.str());
    for (int64_t n : {1, 3}) {
      const auto x = c.uint8 ? torch::randint(0, 256, {n, 3, 24, 24}, torch::kUInt8) : torch::rand({n, 3, 24, 24});
      cec::models_test::check_parity("resnet_spatial_softmax/" + c.norm + "/crop" + std::to_string(c.crop),
                                     enc->forward(x), m.forward({x}).toTensor());
    }
  }
}
