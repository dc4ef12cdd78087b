// Mlp: the TorchScript twin (mlp_script) equals forward for 1 to 3 layers and several batch shapes.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include "models/mlp.h"
#include "models/script_writer.h"
#include "script_parity.h"

using namespace cec::models;

TEST_CASE("mlp: the TorchScript twin equals forward", "[export]") {
  for (int64_t layers : {1, 2, 3}) {
    torch::manual_seed(9);
    Mlp mlp(MlpOptions(10, 16, 5, layers).last_layer_gain(1.0));
    script::Writer W(*mlp, "mlp.");
    W.line(0, "def forward(self, x: Tensor) -> Tensor:");
    mlp_script(W, 1, "y", "x", "mlp", layers);
    W.line(1, "return y");
    auto m = cec::models_test::compile_script(*mlp, "mlp.", W.str());
    for (auto shape : {std::vector<int64_t>{1, 10}, std::vector<int64_t>{7, 10}, std::vector<int64_t>{2, 3, 10}}) {
      const auto x = torch::randn(shape);
      cec::models_test::check_parity("mlp/layers" + std::to_string(layers), mlp->forward(x), m.forward({x}).toTensor());
    }
  }
}
