// The raw-pointer kernels of one-step inference (models/kernels/step_kernels.h) against plain torch
// ops at several shapes, each fp32 body the CPU has (portable, AVX2 + FMA): layer norm, the
// relative bias, attention over a ring of memory slots, the band softmax row and its backward
// (against autograd), the fp32 matrix-vector layer, and the fp16 linear layer where the CPU has
// AVX-512 and CEC_FAST_KERNELS=1 asks for it (elsewhere: it refuses).
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>
#include <vector>

#include "cec/core/error.h"
#include "models/kernels/step_kernels.h"

namespace k = cec::models::kernels;

namespace {

float* fp(torch::Tensor& t) { return t.data_ptr<float>(); }

bool close(const torch::Tensor& a, const torch::Tensor& b, double rtol = 1e-5, double atol = 1e-6) {
  return torch::allclose(a, b, rtol, atol);
}

// The fp32 bodies this CPU has: portable always, AVX2 + FMA where the CPU has them. Each is
// checked against the same torch reference; the process's choice is restored after.
std::vector<k::Fp32Isa> isas() {
  std::vector<k::Fp32Isa> out{k::Fp32Isa::portable};
  if (k::cpu_has_avx2()) out.push_back(k::Fp32Isa::avx2);
  else WARN("this CPU has no AVX2 + FMA: only the portable bodies are tested");
  return out;
}

struct IsaScope {
  explicit IsaScope(k::Fp32Isa isa) : previous(k::set_fp32_isa(isa)) {}
  ~IsaScope() { k::set_fp32_isa(previous); }
  k::Fp32Isa previous;
};

}  // namespace

TEST_CASE("step kernels: the fast path is on only when CEC_FAST_KERNELS=1 asks for it", "[kernels]") {
  const char* v = std::getenv("CEC_FAST_KERNELS");
  if (v == nullptr || std::string(v) != "1") CHECK_FALSE(k::has_avx512());
  WARN("AVX-512 fp16 kernels " << (k::has_avx512() ? "in use" : "not in use (the portable bodies are tested)"));
}

TEST_CASE("step kernels: layer_norm_row equals torch::layer_norm", "[kernels]") {
  torch::manual_seed(1);
  for (int64_t D : {1, 3, 16, 17, 256}) {
    INFO("D " << D);
    auto x = torch::randn({D}) * 3 + 1, gamma = torch::randn({D}), beta = torch::randn({D});
    auto y = torch::empty({D});
    k::layer_norm_row(fp(x), fp(gamma), fp(beta), fp(y), D, 1e-5f);
    CHECK(close(y, torch::layer_norm(x, {D}, gamma, beta, 1e-5), 1e-4, 1e-5));
    // In place, as the Transformer-XL calls it.
    auto z = x.clone();
    k::layer_norm_row(fp(z), fp(gamma), fp(beta), fp(z), D, 1e-5f);
    CHECK(torch::equal(z, y));
  }
}

TEST_CASE("step kernels: rel_bias is the product of the coefficients and the basis", "[kernels]") {
  torch::manual_seed(2);
  for (const auto isa : isas())
  for (auto [H, n, M] : {std::array<int64_t, 3>{1, 1, 1}, {2, 3, 5}, {8, 4, 16}, {3, 2, 37}, {4, 6, 100}}) {
    const IsaScope scope(isa);
    INFO(k::fp32_isa_name(isa) << " H " << H << " n " << n << " M " << M);
    auto r = torch::randn({H, n}), basis = torch::randn({n, M}), bias = torch::empty({H, M});
    k::rel_bias(fp(r), fp(basis), H, n, M, fp(bias));
    CHECK(close(bias, torch::matmul(r, basis)));
  }
}

TEST_CASE("step kernels: attend_ring equals a masked softmax over the slots with age-indexed bias", "[kernels]") {
  torch::manual_seed(3);
  struct Shape {
    int64_t M, H, dh, newest;
  };
  for (const auto isa : isas())
  for (const Shape s : {Shape{1, 1, 4, 0}, {5, 2, 3, 2}, {17, 4, 16, 16}, {64, 8, 20, 10}, {33, 3, 17, 0},
                        {1000, 8, 32, 999}}) {
    const IsaScope scope(isa);
    const int64_t D = s.H * s.dh;
    INFO(k::fp32_isa_name(isa) << " M " << s.M << " H " << s.H << " dh " << s.dh << " newest " << s.newest);
    auto q = torch::randn({D}), kk = torch::randn({s.M, D}), v = torch::randn({s.M, D});
    auto bias = torch::randn({s.H, s.M});
    auto valid = torch::rand({s.M}) < 0.7;
    valid[s.newest] = true;  // the newest slot (the query's own step) is always attendable
    const float scale = 0.37f;
    auto out = torch::empty({D}), scratch = torch::empty({s.H * s.M});
    k::attend_ring(fp(q), fp(kk), fp(v), valid.data_ptr<bool>(), fp(bias), s.M, D, s.H, s.newest, scale, fp(out),
                   fp(scratch));
    // Reference: slot j has age (newest - j) mod M; invalid slots get probability 0.
    const auto ages = (s.newest - torch::arange(s.M) + s.M).remainder(s.M);
    const auto qh = q.view({s.H, 1, s.dh}), kh = kk.view({s.M, s.H, s.dh}).permute({1, 2, 0});
    auto logits = torch::matmul(qh, kh).squeeze(1) * scale + bias.index_select(1, ages);  // [H, M]
    logits = logits.masked_fill(valid.logical_not().view({1, s.M}), -INFINITY);
    const auto p = torch::softmax(logits, 1);
    const auto ref = torch::matmul(p.unsqueeze(1), v.view({s.M, s.H, s.dh}).permute({1, 0, 2})).view({D});
    CHECK(close(out, ref));
  }
  // More than 64 heads are refused (the kernel's per-head scratch).
  std::vector<float> buf(65 * 2, 0.0f), out(65), scratch(65);
  bool valid[1] = {true};
  CHECK_THROWS_AS(k::attend_ring(buf.data(), buf.data(), buf.data(), valid, buf.data(), 1, 65, 65, 0, 1.0f, out.data(),
                                 scratch.data()),
                  cec::Error);
}

TEST_CASE("step kernels: softmax_band_row is a softmax over [clo, chi] and zero elsewhere", "[kernels]") {
  torch::manual_seed(4);
  struct Row {
    int64_t clo, chi, width;
  };
  for (const auto isa : isas())
  for (const Row r : {Row{0, 0, 1}, {0, 9, 10}, {3, 3, 8}, {2, 20, 30}, {5, 36, 40}, {0, 70, 71}, {17, 80, 100}}) {
    const IsaScope scope(isa);
    INFO(k::fp32_isa_name(isa) << " clo " << r.clo << " chi " << r.chi << " width " << r.width);
    auto s = torch::randn({r.width}) * 4, bias = torch::randn({r.width});
    const float scale = 0.25f;
    auto expected = torch::zeros({r.width});
    const int64_t len = r.chi - r.clo + 1;
    expected.narrow(0, r.clo, len).copy_(torch::softmax(s.narrow(0, r.clo, len) * scale + bias.narrow(0, r.clo, len), 0));
    auto got = s.clone();
    k::softmax_band_row(fp(got), fp(bias), r.clo, r.chi, r.width, scale);
    CHECK(close(got, expected));
    CHECK(got.narrow(0, 0, r.clo).abs().sum().item<float>() == 0.0f);
    CHECK(got.narrow(0, r.chi + 1, r.width - r.chi - 1).abs().sum().item<float>() == 0.0f);

    // Backward: dL/dz of L = sum(p * g), with p the band softmax of z, by autograd on the same row.
    auto z = (s * scale + bias).clone().requires_grad_(true);
    auto g = torch::randn({r.width});
    const auto p = torch::cat({torch::zeros({r.clo}), torch::softmax(z.narrow(0, r.clo, len), 0),
                               torch::zeros({r.width - r.chi - 1})});
    (p * g).sum().backward();
    auto d = g.clone();
    k::softmax_band_row_backward(fp(got), fp(d), r.clo, r.chi, r.width);
    CHECK(close(d, z.grad(), 1e-4, 1e-6));
  }
}

TEST_CASE("step kernels: the AVX2 bodies are the default where the CPU has them", "[kernels]") {
  const char* v = std::getenv("CEC_PORTABLE_KERNELS");
  const bool portable = v != nullptr && std::string(v) == "1";
  CHECK(k::fp32_isa() == (k::cpu_has_avx2() && !portable ? k::Fp32Isa::avx2 : k::Fp32Isa::portable));
  if (!k::cpu_has_avx2()) CHECK_THROWS_AS(k::set_fp32_isa(k::Fp32Isa::avx2), cec::Error);
}

TEST_CASE("step kernels: linear_f32 equals x . w^T + bias, or refuses", "[kernels]") {
  torch::manual_seed(6);
  {
    const IsaScope scope(k::Fp32Isa::portable);
    std::vector<float> w(8, 0.0f), x(8, 0.0f), y(1, 0.0f);
    CHECK_THROWS_AS(k::linear_f32(w.data(), nullptr, x.data(), y.data(), 1, 1, 8, false, false), cec::Error);
  }
  if (!k::cpu_has_avx2()) return;
  const IsaScope scope(k::Fp32Isa::avx2);
  std::vector<float> w(12, 0.0f), x(12, 0.0f), y(1, 0.0f);
  CHECK_THROWS_AS(k::linear_f32(w.data(), nullptr, x.data(), y.data(), 1, 1, 12, false, false), cec::Error);
  for (auto [B, O, I] : {std::array<int64_t, 3>{1, 1, 8}, {1, 7, 24}, {3, 16, 48}, {2, 33, 256}, {7, 1024, 256}}) {
    for (bool with_bias : {false, true})
      for (bool accumulate : {false, true})
        for (bool relu : {false, true}) {
          INFO("B " << B << " O " << O << " I " << I << " bias " << with_bias << " accumulate " << accumulate
                    << " relu " << relu);
          auto w = torch::randn({O, I}), bias = torch::randn({O}), x = torch::randn({B, I});
          auto y0 = torch::randn({B, O}), y = y0.clone();
          k::linear_f32(fp(w), with_bias ? fp(bias) : nullptr, fp(x), fp(y), B, O, I, accumulate, relu);
          auto ref = torch::matmul(x.to(torch::kDouble), w.to(torch::kDouble).t());
          if (with_bias) ref = ref + bias.to(torch::kDouble);
          if (accumulate) ref = ref + y0.to(torch::kDouble);
          if (relu) ref = ref.clamp_min(0);
          CHECK(close(y.to(torch::kDouble), ref, 1e-5, 1e-5));
        }
  }
}

TEST_CASE("step kernels: linear_f16 equals x . w^T + bias with fp16 weights, or refuses", "[kernels]") {
  torch::manual_seed(5);
  // The kernel runs wherever the CPU has it; step() uses it only with CEC_FAST_KERNELS=1.
  const char* fast = std::getenv("CEC_FAST_KERNELS");
  CHECK(k::fp16_step_enabled() == (k::fp16_linear_supported() && fast != nullptr && std::string(fast) == "1"));
  if (!k::fp16_linear_supported()) {
    WARN("this CPU has neither AVX-512 nor AVX2 + F16C: linear_f16 is not tested");
    std::vector<uint16_t> w(16, 0);
    std::vector<float> x(16, 0.0f), y(1, 0.0f);
    CHECK_THROWS_AS(k::linear_f16(w.data(), nullptr, x.data(), y.data(), 1, 1, 16, false, false), cec::Error);
    return;
  }
  for (auto [B, O, I] : {std::array<int64_t, 3>{1, 1, 16}, {1, 9, 32}, {3, 16, 48}, {2, 33, 256}}) {
    for (bool accumulate : {false, true})
      for (bool relu : {false, true}) {
        INFO("B " << B << " O " << O << " I " << I << " accumulate " << accumulate << " relu " << relu);
        auto w16 = torch::randn({O, I}).to(torch::kHalf), bias = torch::randn({O}), x = torch::randn({B, I});
        auto y0 = torch::randn({B, O}), y = y0.clone();
        k::linear_f16(reinterpret_cast<const uint16_t*>(w16.data_ptr<at::Half>()), fp(bias), fp(x), fp(y), B, O, I,
                      accumulate, relu);
        auto ref = torch::matmul(x, w16.to(torch::kFloat32).t()) + bias + (accumulate ? y0 : torch::zeros_like(y0));
        if (relu) ref = ref.clamp_min(0);
        CHECK(close(y, ref, 1e-4, 1e-4));
      }
  }
  std::vector<uint16_t> w(8, 0);
  std::vector<float> x(8, 0.0f), y(1, 0.0f);
  CHECK_THROWS_AS(k::linear_f16(w.data(), nullptr, x.data(), y.data(), 1, 1, 8, false, false), cec::Error);
}
