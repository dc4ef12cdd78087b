// The band attention kernel (models/kernels/band_attention.h) against the formula of its header
// written with plain torch ops (a dense [B, H, T, L] masked softmax), outputs and the gradients of
// q, k, v, rel and basis, in double and float, at shapes on both sides of its 64-row blocks. The
// Transformer-XL's own chunked-versus-dense invariants are in test_transformer_xl.cpp.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include "cec/core/error.h"
#include "models/kernels/band_attention.h"

using cec::models::kernels::band_attention;

namespace {

// logit[b,h,i,j] = q_i . k_j / dh + sum_k rel[b,i,h*n+k] basis[k, M+i-j] for lo[b,i] <= j <= M+i,
// softmax over j, then the weighted sum of v_j. Plain ops, differentiable by autograd.
torch::Tensor reference(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v, const torch::Tensor& rel,
                        const torch::Tensor& basis, const torch::Tensor& lo, int64_t H) {
  const int64_t B = q.size(0), T = q.size(1), D = q.size(2), L = k.size(1), M = L - T, dh = D / H, n = basis.size(0);
  const auto qh = q.view({B, T, H, dh}).permute({0, 2, 1, 3});  // [B,H,T,dh]
  const auto kh = k.view({B, L, H, dh}).permute({0, 2, 1, 3});  // [B,H,L,dh]
  const auto vh = v.view({B, L, H, dh}).permute({0, 2, 1, 3});
  torch::Tensor logits = torch::matmul(qh, kh.transpose(2, 3)) / static_cast<double>(dh);  // [B,H,T,L]
  // bias_age[b,h,i,d] for the key offset d = M + i - j in [0, M).
  const auto bias_age = torch::matmul(rel.view({B, T, H, n}).permute({0, 2, 1, 3}), basis);  // [B,H,T,M]
  const auto i_idx = torch::arange(T).view({T, 1}), j_idx = torch::arange(L).view({1, L});
  const auto offset = M + i_idx - j_idx;  // [T, L]
  const auto in_band = (offset >= 0) & (offset < M);
  const auto gather_idx = offset.clamp(0, M - 1).expand({B, H, T, L});
  const auto bias = torch::gather(bias_age, 3, gather_idx);
  const auto visible = in_band.view({1, 1, T, L}) & (j_idx.view({1, 1, 1, L}) >= lo.view({B, 1, T, 1})) &
                       (j_idx.view({1, 1, 1, L}) <= (M + i_idx).view({1, 1, T, 1}));
  logits = (logits + bias).masked_fill(visible.logical_not(), -std::numeric_limits<double>::infinity());
  const auto p = torch::softmax(logits, 3);
  return torch::matmul(p, vh).permute({0, 2, 1, 3}).reshape({B, T, D});
}

struct Case {
  int64_t B, T, M, H, dh, n;
};

// Random inputs; lo[b,i] is drawn in [i+1, M+i] so that every query sees 1..M keys.
struct Inputs {
  torch::Tensor q, k, v, rel, basis, lo;
};

Inputs inputs(const Case& c, torch::Dtype dtype, uint64_t seed) {
  torch::manual_seed(seed);
  const auto o = torch::TensorOptions().dtype(dtype);
  const int64_t D = c.H * c.dh, L = c.M + c.T;
  Inputs in;
  in.q = torch::randn({c.B, c.T, D}, o);
  in.k = torch::randn({c.B, L, D}, o);
  in.v = torch::randn({c.B, L, D}, o);
  in.rel = torch::randn({c.B, c.T, c.H * c.n}, o);
  in.basis = torch::randn({c.n, c.M}, o);
  const auto i = torch::arange(c.T).view({1, c.T});
  in.lo = i + 1 + torch::randint(0, c.M, {c.B, c.T}, torch::kLong);
  // Some rows see the whole band, some only themselves.
  in.lo.index_put_({0, 0}, 1);
  in.lo.index_put_({c.B - 1, c.T - 1}, c.M + c.T - 1);
  return in;
}

const Case kCases[] = {
    {1, 1, 1, 1, 4, 1},    // one query, one memory slot
    {2, 5, 3, 2, 3, 2},    // odd head width
    {1, 64, 16, 4, 8, 3},  // exactly one block of rows
    {2, 70, 20, 2, 6, 4},  // a full block and a partial one
    {1, 130, 7, 3, 5, 2},  // three blocks, memory shorter than the chunk
    {3, 9, 40, 1, 16, 5},  // memory longer than the chunk
};

}  // namespace

TEST_CASE("band attention equals the dense masked softmax in double, outputs and all gradients", "[kernels]") {
  for (const Case& c : kCases) {
    INFO("B " << c.B << " T " << c.T << " M " << c.M << " H " << c.H << " dh " << c.dh << " n " << c.n);
    Inputs a = inputs(c, torch::kFloat64, 1 + c.T);
    Inputs b = inputs(c, torch::kFloat64, 1 + c.T);
    for (auto* t : {&a.q, &a.k, &a.v, &a.rel, &a.basis, &b.q, &b.k, &b.v, &b.rel, &b.basis}) t->requires_grad_(true);
    const auto out = band_attention(a.q, a.k, a.v, a.rel, a.basis, a.lo, c.H);
    const auto ref = reference(b.q, b.k, b.v, b.rel, b.basis, b.lo, c.H);
    REQUIRE(out.sizes() == ref.sizes());
    CHECK(torch::allclose(out, ref, 1e-10, 1e-12));
    const auto g = torch::randn_like(ref);
    (out * g).sum().backward();
    (ref * g).sum().backward();
    CHECK(torch::allclose(a.q.grad(), b.q.grad(), 1e-9, 1e-11));
    CHECK(torch::allclose(a.k.grad(), b.k.grad(), 1e-9, 1e-11));
    CHECK(torch::allclose(a.v.grad(), b.v.grad(), 1e-9, 1e-11));
    CHECK(torch::allclose(a.rel.grad(), b.rel.grad(), 1e-9, 1e-11));
    CHECK(torch::allclose(a.basis.grad(), b.basis.grad(), 1e-9, 1e-11));
  }
}

TEST_CASE("band attention in float (its rows through softmax_band_row) matches the double reference", "[kernels]") {
  for (const Case& c : kCases) {
    INFO("B " << c.B << " T " << c.T << " M " << c.M << " H " << c.H);
    Inputs f = inputs(c, torch::kFloat32, 50 + c.M);
    Inputs d = inputs(c, torch::kFloat64, 50 + c.M);
    // The same values in both precisions: the float inputs are the double ones rounded.
    f.q = d.q.to(torch::kFloat32), f.k = d.k.to(torch::kFloat32), f.v = d.v.to(torch::kFloat32);
    f.rel = d.rel.to(torch::kFloat32), f.basis = d.basis.to(torch::kFloat32);
    for (auto* t : {&f.q, &f.k, &f.v, &f.rel, &f.basis, &d.q, &d.k, &d.v, &d.rel, &d.basis}) t->requires_grad_(true);
    const auto out = band_attention(f.q, f.k, f.v, f.rel, f.basis, d.lo, c.H);
    const auto ref = reference(d.q, d.k, d.v, d.rel, d.basis, d.lo, c.H);
    CHECK(out.scalar_type() == torch::kFloat32);
    CHECK(torch::allclose(out.to(torch::kFloat64), ref, 1e-4, 1e-5));
    const auto g = torch::randn_like(ref);
    (out * g.to(torch::kFloat32)).sum().backward();
    (ref * g).sum().backward();
    CHECK(torch::allclose(f.q.grad().to(torch::kFloat64), d.q.grad(), 1e-3, 1e-4));
    CHECK(torch::allclose(f.k.grad().to(torch::kFloat64), d.k.grad(), 1e-3, 1e-4));
    CHECK(torch::allclose(f.v.grad().to(torch::kFloat64), d.v.grad(), 1e-3, 1e-4));
    CHECK(torch::allclose(f.rel.grad().to(torch::kFloat64), d.rel.grad(), 1e-3, 1e-4));
    CHECK(torch::allclose(f.basis.grad().to(torch::kFloat64), d.basis.grad(), 1e-3, 1e-4));
  }
}

TEST_CASE("band attention: a query that sees only itself returns its own value row", "[kernels]") {
  // lo = M + i: the band holds key M + i alone, so the softmax is 1 there whatever the logits.
  const int64_t B = 1, T = 4, M = 3, D = 4, H = 2;
  torch::manual_seed(3);
  const auto q = torch::randn({B, T, D}, torch::kFloat64), k = torch::randn({B, M + T, D}, torch::kFloat64);
  const auto v = torch::randn({B, M + T, D}, torch::kFloat64);
  const auto lo = (torch::arange(T) + M).view({B, T});
  const auto out = band_attention(q, k, v, torch::randn({B, T, H * 2}, torch::kFloat64),
                                  torch::randn({2, M}, torch::kFloat64), lo, H);
  CHECK(torch::allclose(out, v.narrow(1, M, T), 0, 1e-14));
}

TEST_CASE("band attention: inconsistent shapes are errors", "[kernels]") {
  const auto q = torch::zeros({1, 4, 6}), k = torch::zeros({1, 7, 6}), rel = torch::zeros({1, 4, 4});
  const auto basis = torch::zeros({2, 3});
  const auto lo = torch::ones({1, 4}, torch::kLong);
  CHECK_NOTHROW(band_attention(q, k, k, rel, basis, lo, 2));
  CHECK_THROWS_AS(band_attention(q, k, k, rel, basis, lo, 4), cec::Error);                       // 6 % 4
  CHECK_THROWS_AS(band_attention(q, torch::zeros({1, 4, 6}), torch::zeros({1, 4, 6}), rel, basis, lo, 2), cec::Error);
  CHECK_THROWS_AS(band_attention(q, k, k, rel, torch::zeros({2, 4}), lo, 2), cec::Error);        // M = L - T
  CHECK_THROWS_AS(band_attention(q, k, k, torch::zeros({1, 4, 3}), basis, lo, 2), cec::Error);   // heads * n
  CHECK_THROWS_AS(band_attention(q, k, k, rel, basis, torch::ones({1, 3}, torch::kLong), 2), cec::Error);
  CHECK_THROWS_AS(band_attention(q, k, torch::zeros({1, 6, 6}), rel, basis, lo, 2), cec::Error);
}
