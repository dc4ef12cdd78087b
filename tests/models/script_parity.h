// Shared pieces of the parity tests of the modules' TorchScript twins (models/*: `*_script`): a
// TorchScript module compiled from emitted source over a native module's weights, and the check
// that prints one line per comparison.
#pragma once
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <cstdio>
#include <set>
#include <string>

#include "models/script_writer.h"

namespace cec::models_test {

// Absolute tolerance of every parity check: both sides compute in float32 with the same ops, so
// they differ by rounding only (values are O(1); a reordered sum costs a few ulp).
inline constexpr double kParityTol = 1e-5;

// The emitted source compiled against the weights of `native` (registered under `prefix`, the
// prefix the Writer was given).
inline torch::jit::Module compile_script(const torch::nn::Module& native, const std::string& prefix,
                                         const std::string& source) {
  torch::jit::Module m("ScriptParity");
  std::set<std::string> used;
  models::script::copy_weights(m, native, prefix, used);
  m.define(source);
  m.eval();
  return m;
}

// Prints "parity <what> <shape>: max_abs_diff <d> (tol 1e-05)" and checks d against kParityTol.
inline void check_parity(const std::string& what, const torch::Tensor& native, const torch::Tensor& scripted) {
  REQUIRE(native.sizes() == scripted.sizes());
  const double d =
      native.numel() == 0 ? 0.0 : (native.to(torch::kFloat64) - scripted.to(torch::kFloat64)).abs().max().item<double>();
  std::printf("parity %s %s: max_abs_diff %.3g (tol %.0e)\n", what.c_str(), c10::str(native.sizes()).c_str(), d,
              kParityTol);
  CHECK(d <= kParityTol);
}

}  // namespace cec::models_test
