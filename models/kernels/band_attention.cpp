// Band attention as a custom autograd function. Each (batch, head) pair is processed by one thread,
// in blocks of query rows whose visible keys form one contiguous key range, so every product is a
// 2-D matrix product that reaches the BLAS (batched products do not in this LibTorch build).
#include "models/kernels/band_attention.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cec/core/error.h"
#include "models/kernels/step_kernels.h"

namespace cec::models::kernels {
namespace {

// Query rows per block: a block of R rows reads R + M - 1 keys, so small blocks waste less work on
// the masked triangle while large ones make longer matrix products.
constexpr int64_t kBlockRows = 64;

struct Geometry {
  int64_t B, T, L, M, D, H, dh, n, nblk;
  int64_t rows(int64_t blk) const { return std::min(kBlockRows, T - blk * kBlockRows); }
  int64_t width(int64_t blk) const { return rows(blk) + M - 1; }
};

Geometry geometry(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& basis, int64_t heads) {
  Geometry g{};
  g.B = q.size(0);
  g.T = q.size(1);
  g.D = q.size(2);
  g.L = k.size(1);
  g.M = g.L - g.T;
  g.H = heads;
  g.dh = g.D / heads;
  g.n = basis.size(0);
  g.nblk = (g.T + kBlockRows - 1) / kBlockRows;
  return g;
}

// Softmax of one block row over its visible columns [clo, chi] of S (scaled q.k) plus the bias
// row rb (indexed by c - r); writes probabilities in place and zeros elsewhere in [0, width).
// float rows use the vectorised kernel; double (tests) this loop.
template <class scalar_t>
void softmax_row(scalar_t* s, const scalar_t* rb_shifted, int64_t clo, int64_t chi, int64_t width, scalar_t scale) {
  scalar_t mx = -std::numeric_limits<scalar_t>::infinity();
  for (int64_t c = clo; c <= chi; ++c) {
    const scalar_t z = s[c] * scale + rb_shifted[c];
    s[c] = z;
    mx = std::max(mx, z);
  }
  scalar_t sum = 0;
  for (int64_t c = clo; c <= chi; ++c) {
    const scalar_t e = std::exp(s[c] - mx);
    s[c] = e;
    sum += e;
  }
  const scalar_t inv = scalar_t(1) / sum;
  for (int64_t c = clo; c <= chi; ++c) s[c] *= inv;
  std::fill(s, s + clo, scalar_t(0));
  std::fill(s + chi + 1, s + width, scalar_t(0));
}

template <>
void softmax_row<float>(float* s, const float* rb_shifted, int64_t clo, int64_t chi, int64_t width, float scale) {
  softmax_band_row(s, rb_shifted, clo, chi, width, scale);
}

template <class scalar_t>
void softmax_row_backward(const scalar_t* p, scalar_t* d, int64_t clo, int64_t chi, int64_t width) {
  scalar_t delta = 0;
  for (int64_t c = clo; c <= chi; ++c) delta += p[c] * d[c];
  for (int64_t c = clo; c <= chi; ++c) d[c] = p[c] * (d[c] - delta);
  std::fill(d, d + clo, scalar_t(0));
  std::fill(d + chi + 1, d + width, scalar_t(0));
}

template <>
void softmax_row_backward<float>(const float* p, float* d, int64_t clo, int64_t chi, int64_t width) {
  softmax_band_row_backward(p, d, clo, chi, width);
}

class BandAttention : public torch::autograd::Function<BandAttention> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, torch::Tensor q, torch::Tensor k,
                               torch::Tensor v, torch::Tensor rel, torch::Tensor basis, torch::Tensor lo,
                               int64_t heads) {
    q = q.contiguous();
    k = k.contiguous();
    v = v.contiguous();
    rel = rel.contiguous();
    lo = lo.to(torch::kLong).contiguous();
    const Geometry g = geometry(q, k, basis, heads);
    const torch::Tensor basisrev_nm = basis.flip({1}).contiguous();
    // Probabilities of every block, kept for the backward pass.
    torch::Tensor p = torch::empty({g.B * g.H, g.nblk, kBlockRows, kBlockRows + g.M - 1}, q.options());
    torch::Tensor o = torch::empty({g.B, g.T, g.D}, q.options());

    AT_DISPATCH_FLOATING_TYPES(q.scalar_type(), "band_attention_forward", [&] {
      const scalar_t scale = scalar_t(1) / static_cast<scalar_t>(g.dh);
      at::parallel_for(0, g.B * g.H, 1, [&](int64_t begin, int64_t end) {
        torch::Tensor rb = torch::empty({kBlockRows, g.M}, q.options());
        for (int64_t pair = begin; pair < end; ++pair) {
          const int64_t b = pair / g.H, h = pair % g.H;
          const torch::Tensor qh = q[b].narrow(1, h * g.dh, g.dh);
          const torch::Tensor kh = k[b].narrow(1, h * g.dh, g.dh);
          const torch::Tensor vh = v[b].narrow(1, h * g.dh, g.dh);
          const torch::Tensor rh = rel[b].narrow(1, h * g.n, g.n);
          const torch::Tensor oh = o[b].narrow(1, h * g.dh, g.dh);
          const int64_t* lo_t = lo.data_ptr<int64_t>() + b * g.T;
          for (int64_t blk = 0; blk < g.nblk; ++blk) {
            const int64_t i0 = blk * kBlockRows, rows = g.rows(blk), width = g.width(blk);
            torch::Tensor s = p[pair][blk].narrow(0, 0, rows).narrow(1, 0, width);
            torch::Tensor rbr = rb.narrow(0, 0, rows);
            at::mm_out(s, qh.narrow(0, i0, rows), kh.narrow(0, i0 + 1, width).t());
            at::mm_out(rbr, rh.narrow(0, i0, rows), basisrev_nm);
            scalar_t* s0 = s.data_ptr<scalar_t>();
            const scalar_t* rb0 = rbr.data_ptr<scalar_t>();
            const int64_t ld = s.stride(0);
            for (int64_t r = 0; r < rows; ++r) {
              const int64_t clo = lo_t[i0 + r] - i0 - 1, chi = r + g.M - 1;
              softmax_row(s0 + r * ld, rb0 + r * g.M - r, clo, chi, width, scale);
            }
            torch::Tensor out = oh.narrow(0, i0, rows);
            at::mm_out(out, s, vh.narrow(0, i0 + 1, width));
          }
        }
      });
    });
    ctx->save_for_backward({q, k, v, rel, basisrev_nm, lo, p});
    ctx->saved_data["heads"] = heads;
    return o;
  }

  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grad_outputs) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &q = saved[0], &k = saved[1], &v = saved[2], &rel = saved[3], &basisrev_nm = saved[4],
                        &lo = saved[5], &p = saved[6];
    const int64_t heads = ctx->saved_data["heads"].toInt();
    const torch::Tensor go = grad_outputs[0].contiguous();
    const Geometry g = geometry(q, k, basisrev_nm, heads);

    torch::Tensor dq = torch::zeros_like(q), dk = torch::zeros_like(k), dv = torch::zeros_like(v);
    torch::Tensor drel = torch::zeros_like(rel);
    const int64_t threads = at::get_num_threads();
    torch::Tensor dbasisrev_tnm = torch::zeros({threads, g.n, g.M}, q.options());

    AT_DISPATCH_FLOATING_TYPES(q.scalar_type(), "band_attention_backward", [&] {
      const scalar_t scale = scalar_t(1) / static_cast<scalar_t>(g.dh);
      at::parallel_for(0, g.B * g.H, 1, [&](int64_t begin, int64_t end) {
        torch::Tensor dp_buf = torch::empty({kBlockRows, kBlockRows + g.M - 1}, q.options());
        torch::Tensor drb = torch::empty({kBlockRows, g.M}, q.options());
        torch::Tensor dbasisrev = dbasisrev_tnm[at::get_thread_num()];
        for (int64_t pair = begin; pair < end; ++pair) {
          const int64_t b = pair / g.H, h = pair % g.H;
          const torch::Tensor qh = q[b].narrow(1, h * g.dh, g.dh), dqh = dq[b].narrow(1, h * g.dh, g.dh);
          const torch::Tensor kh = k[b].narrow(1, h * g.dh, g.dh), dkh = dk[b].narrow(1, h * g.dh, g.dh);
          const torch::Tensor vh = v[b].narrow(1, h * g.dh, g.dh), dvh = dv[b].narrow(1, h * g.dh, g.dh);
          const torch::Tensor rh = rel[b].narrow(1, h * g.n, g.n), drelh = drel[b].narrow(1, h * g.n, g.n);
          const torch::Tensor goh = go[b].narrow(1, h * g.dh, g.dh);
          const int64_t* lo_t = lo.data_ptr<int64_t>() + b * g.T;
          for (int64_t blk = 0; blk < g.nblk; ++blk) {
            const int64_t i0 = blk * kBlockRows, rows = g.rows(blk), width = g.width(blk);
            const torch::Tensor pb = p[pair][blk].narrow(0, 0, rows).narrow(1, 0, width);
            const torch::Tensor gob = goh.narrow(0, i0, rows);
            const torch::Tensor krng = kh.narrow(0, i0 + 1, width), vrng = vh.narrow(0, i0 + 1, width);
            torch::Tensor ds = dp_buf.narrow(0, 0, rows).narrow(1, 0, width);
            torch::Tensor drbr = drb.narrow(0, 0, rows);
            at::mm_out(ds, gob, vrng.t());
            // dS = P * (dP - sum_c P dP), restricted to the visible band; the bias gradient is dS
            // read along the band (column c = r + e holds offset M - 1 - e).
            const scalar_t* p0 = pb.data_ptr<scalar_t>();
            scalar_t* ds0 = ds.data_ptr<scalar_t>();
            scalar_t* drb0 = drbr.data_ptr<scalar_t>();
            const int64_t ldp = pb.stride(0), lds = ds.stride(0);
            for (int64_t r = 0; r < rows; ++r) {
              const int64_t clo = lo_t[i0 + r] - i0 - 1, chi = r + g.M - 1;
              const scalar_t* prow = p0 + r * ldp;
              scalar_t* drow = ds0 + r * lds;
              softmax_row_backward(prow, drow, clo, chi, width);
              std::copy(drow + r, drow + r + g.M, drb0 + r * g.M);
            }
            torch::Tensor drel_blk = drelh.narrow(0, i0, rows);
            at::mm_out(drel_blk, drbr, basisrev_nm.t());
            dbasisrev.addmm_(rh.narrow(0, i0, rows).t(), drbr);
            dqh.narrow(0, i0, rows).addmm_(ds, krng, 1, scale);
            dkh.narrow(0, i0 + 1, width).addmm_(ds.t(), qh.narrow(0, i0, rows), 1, scale);
            dvh.narrow(0, i0 + 1, width).addmm_(pb.t(), gob);
          }
        }
      });
    });
    const torch::Tensor dbasis = dbasisrev_tnm.sum(0).flip({1});
    return {dq, dk, dv, drel, dbasis, torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor band_attention(const torch::Tensor& q_btd, const torch::Tensor& k_bLd, const torch::Tensor& v_bLd,
                             const torch::Tensor& rel_btn, const torch::Tensor& basis_nm, const torch::Tensor& lo_bt,
                             int64_t heads) {
  cec::check(q_btd.dim() == 3 && k_bLd.dim() == 3 && v_bLd.sizes() == k_bLd.sizes(),
             "band_attention: q [B,T,D], k and v [B,L,D] expected");
  cec::check(q_btd.size(0) == k_bLd.size(0) && q_btd.size(2) == k_bLd.size(2) && k_bLd.size(1) > q_btd.size(1),
             "band_attention: k/v must share B and D with q and have L > T");
  cec::check(q_btd.size(2) % heads == 0, "band_attention: D must be a multiple of heads");
  cec::check(basis_nm.dim() == 2 && basis_nm.size(1) == k_bLd.size(1) - q_btd.size(1),
             "band_attention: basis must be [n_basis, M] with M = L - T");
  cec::check(rel_btn.dim() == 3 && rel_btn.size(2) == heads * basis_nm.size(0),
             "band_attention: rel must be [B, T, heads * n_basis]");
  cec::check(lo_bt.sizes() == q_btd.sizes().slice(0, 2), "band_attention: lo must be [B, T]");
  return BandAttention::apply(q_btd, k_bLd, v_bLd, rel_btn, basis_nm, lo_bt, heads);
}

}  // namespace cec::models::kernels
