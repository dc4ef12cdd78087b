// One-step inference kernels and the band softmax rows of training, without LibTorch op overhead.
// Each kernel has up to three bodies chosen at run time: AVX-512 with fp16 weights (opt-in,
// CEC_FAST_KERNELS=1: half the weight traffic, other rounding), AVX2 + FMA in fp32 (the default on
// CPUs that have it) and portable C++ (CEC_PORTABLE_KERNELS=1, or a CPU without AVX2).
#include "models/kernels/step_kernels.h"

#include <immintrin.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>

#include "cec/core/error.h"
#include "cec/core/runtime.h"

namespace cec::models::kernels {
namespace {

#define CEC_AVX512 __attribute__((target("avx512f,avx512bw,avx512vl,avx512dq,fma,f16c")))

// exp(x) for x <= 0 on 16 lanes: 2^n * p(r) with r = x - n ln2 in [-ln2/2, ln2/2] and a degree-6
// Taylor polynomial (relative error < 2e-7); lanes below -87 (and -inf) give exactly 0.
CEC_AVX512 inline __m512 exp16(__m512 x) {
  const __m512 lo = _mm512_set1_ps(-87.0f);
  const __mmask16 live = _mm512_cmp_ps_mask(x, lo, _CMP_GE_OQ);
  x = _mm512_max_ps(x, lo);
  const __m512 n = _mm512_roundscale_ps(_mm512_mul_ps(x, _mm512_set1_ps(1.44269504088896341f)),
                                        _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m512 r = _mm512_fnmadd_ps(n, _mm512_set1_ps(0.693145751953125f), x);
  r = _mm512_fnmadd_ps(n, _mm512_set1_ps(1.428606765330187045e-06f), r);
  __m512 p = _mm512_set1_ps(1.0f / 720.0f);
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 120.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 24.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 6.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(0.5f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f));
  return _mm512_maskz_mov_ps(live, _mm512_scalef_ps(p, n));
}

CEC_AVX512 inline __mmask16 tail_mask(int64_t rem) { return static_cast<__mmask16>((1u << rem) - 1u); }

CEC_AVX512 void linear_f16_avx512(const uint16_t* w_oi, const float* bias_o, const float* x_bi, float* y_bo,
                                  int64_t B, int64_t O, int64_t I, bool accumulate, bool relu) {
  constexpr int64_t kRows = 8;  // independent accumulators to hide the FMA latency
  auto finish = [&](float* y, int64_t o, float v) {
    if (bias_o) v += bias_o[o];
    if (accumulate) v += y[o];
    y[o] = relu ? std::max(v, 0.0f) : v;
  };
  int64_t o = 0;
  for (; o + kRows <= O; o += kRows) {
    const uint16_t* w = w_oi + o * I;
    for (int64_t b = 0; b < B; ++b) {
      const float* x = x_bi + b * I;
      __m512 acc[kRows];
      for (auto& a : acc) a = _mm512_setzero_ps();
      for (int64_t i = 0; i < I; i += 16) {
        const __m512 xv = _mm512_loadu_ps(x + i);
        for (int64_t r = 0; r < kRows; ++r) {
          const __m256i h = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + r * I + i));
          acc[r] = _mm512_fmadd_ps(_mm512_cvtph_ps(h), xv, acc[r]);
        }
      }
      for (int64_t r = 0; r < kRows; ++r) finish(y_bo + b * O, o + r, _mm512_reduce_add_ps(acc[r]));
    }
  }
  for (; o < O; ++o) {
    const uint16_t* w = w_oi + o * I;
    for (int64_t b = 0; b < B; ++b) {
      const float* x = x_bi + b * I;
      __m512 acc = _mm512_setzero_ps();
      for (int64_t i = 0; i < I; i += 16) {
        const __m256i h = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + i));
        acc = _mm512_fmadd_ps(_mm512_cvtph_ps(h), _mm512_loadu_ps(x + i), acc);
      }
      finish(y_bo + b * O, o, _mm512_reduce_add_ps(acc));
    }
  }
}

CEC_AVX512 void attend_ring_avx512(const float* q_d, const float* k_md, const float* v_md, const bool* valid_m,
                                   const float* bias_hm, int64_t M, int64_t D, int64_t H, int64_t newest, float scale,
                                   float* out_d, float* scratch_hm) {
  const int64_t dh = D / H, full = dh / 16, rem = dh % 16;
  const __mmask16 tm = tail_mask(rem);
  const float neg_inf = -std::numeric_limits<float>::infinity();
  for (int64_t s = 0; s < M; ++s) {
    if (!valid_m[s]) {
      for (int64_t h = 0; h < H; ++h) scratch_hm[h * M + s] = neg_inf;
      continue;
    }
    const int64_t age = (newest - s + M) % M;
    const float* krow = k_md + s * D;
    for (int64_t h = 0; h < H; ++h) {
      const float* qh = q_d + h * dh;
      const float* kh = krow + h * dh;
      __m512 acc = _mm512_setzero_ps();
      for (int64_t j = 0; j < full; ++j) acc = _mm512_fmadd_ps(_mm512_loadu_ps(qh + 16 * j), _mm512_loadu_ps(kh + 16 * j), acc);
      if (rem) acc = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(tm, qh + 16 * full), _mm512_maskz_loadu_ps(tm, kh + 16 * full), acc);
      scratch_hm[h * M + s] = _mm512_reduce_add_ps(acc) * scale + bias_hm[h * M + age];
    }
  }
  // Softmax per head; invalid slots become exactly 0.
  float inv[64];
  for (int64_t h = 0; h < H; ++h) {
    float* l = scratch_hm + h * M;
    float mx = neg_inf;
    for (int64_t s = 0; s < M; ++s) mx = std::max(mx, l[s]);
    const __m512 mxv = _mm512_set1_ps(mx);
    __m512 sum = _mm512_setzero_ps();
    int64_t s = 0;
    for (; s + 16 <= M; s += 16) {
      const __m512 e = exp16(_mm512_sub_ps(_mm512_loadu_ps(l + s), mxv));
      _mm512_storeu_ps(l + s, e);
      sum = _mm512_add_ps(sum, e);
    }
    if (s < M) {
      const __mmask16 m = tail_mask(M - s);
      const __m512 e = exp16(_mm512_sub_ps(_mm512_mask_loadu_ps(_mm512_set1_ps(neg_inf), m, l + s), mxv));
      _mm512_mask_storeu_ps(l + s, m, e);
      sum = _mm512_add_ps(sum, _mm512_maskz_mov_ps(m, e));
    }
    inv[h] = 1.0f / _mm512_reduce_add_ps(sum);
  }
  std::fill(out_d, out_d + D, 0.0f);
  for (int64_t s = 0; s < M; ++s) {
    if (!valid_m[s]) continue;
    const float* vrow = v_md + s * D;
    for (int64_t h = 0; h < H; ++h) {
      const __m512 p = _mm512_set1_ps(scratch_hm[h * M + s] * inv[h]);
      float* oh = out_d + h * dh;
      const float* vh = vrow + h * dh;
      for (int64_t j = 0; j < full; ++j)
        _mm512_storeu_ps(oh + 16 * j, _mm512_fmadd_ps(p, _mm512_loadu_ps(vh + 16 * j), _mm512_loadu_ps(oh + 16 * j)));
      if (rem)
        _mm512_mask_storeu_ps(oh + 16 * full, tm,
                              _mm512_fmadd_ps(p, _mm512_maskz_loadu_ps(tm, vh + 16 * full),
                                              _mm512_maskz_loadu_ps(tm, oh + 16 * full)));
    }
  }
}

CEC_AVX512 void rel_bias_avx512(const float* r_hn, const float* basis_nm, int64_t H, int64_t n, int64_t M,
                                float* bias_hm) {
  for (int64_t h = 0; h < H; ++h) {
    float* out = bias_hm + h * M;
    for (int64_t d = 0; d < M; d += 16) {
      const __mmask16 m = M - d >= 16 ? static_cast<__mmask16>(0xFFFF) : tail_mask(M - d);
      __m512 acc = _mm512_setzero_ps();
      for (int64_t k = 0; k < n; ++k)
        acc = _mm512_fmadd_ps(_mm512_set1_ps(r_hn[h * n + k]), _mm512_maskz_loadu_ps(m, basis_nm + k * M + d), acc);
      _mm512_mask_storeu_ps(out + d, m, acc);
    }
  }
}

CEC_AVX512 void softmax_band_row_avx512(float* s, const float* bias, int64_t clo, int64_t chi, int64_t width,
                                        float scale) {
  const __m512 sc = _mm512_set1_ps(scale);
  __m512 mx = _mm512_set1_ps(-std::numeric_limits<float>::infinity());
  const int64_t end = chi + 1;
  for (int64_t c = clo; c < end; c += 16) {
    const __mmask16 m = end - c >= 16 ? static_cast<__mmask16>(0xFFFF) : tail_mask(end - c);
    const __m512 z = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(m, s + c), sc, _mm512_maskz_loadu_ps(m, bias + c));
    _mm512_mask_storeu_ps(s + c, m, z);
    mx = _mm512_mask_max_ps(mx, m, mx, z);
  }
  const __m512 mxv = _mm512_set1_ps(_mm512_reduce_max_ps(mx));
  __m512 sum = _mm512_setzero_ps();
  for (int64_t c = clo; c < end; c += 16) {
    const __mmask16 m = end - c >= 16 ? static_cast<__mmask16>(0xFFFF) : tail_mask(end - c);
    const __m512 e = _mm512_maskz_mov_ps(m, exp16(_mm512_sub_ps(_mm512_maskz_loadu_ps(m, s + c), mxv)));
    _mm512_mask_storeu_ps(s + c, m, e);
    sum = _mm512_add_ps(sum, e);
  }
  const __m512 inv = _mm512_set1_ps(1.0f / _mm512_reduce_add_ps(sum));
  for (int64_t c = clo; c < end; c += 16) {
    const __mmask16 m = end - c >= 16 ? static_cast<__mmask16>(0xFFFF) : tail_mask(end - c);
    _mm512_mask_storeu_ps(s + c, m, _mm512_mul_ps(_mm512_maskz_loadu_ps(m, s + c), inv));
  }
  std::fill(s, s + clo, 0.0f);
  std::fill(s + end, s + width, 0.0f);
}

CEC_AVX512 void softmax_band_row_backward_avx512(const float* p, float* d, int64_t clo, int64_t chi, int64_t width) {
  const int64_t end = chi + 1;
  __m512 acc = _mm512_setzero_ps();
  for (int64_t c = clo; c < end; c += 16) {
    const __mmask16 m = end - c >= 16 ? static_cast<__mmask16>(0xFFFF) : tail_mask(end - c);
    acc = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(m, p + c), _mm512_maskz_loadu_ps(m, d + c), acc);
  }
  const __m512 delta = _mm512_set1_ps(_mm512_reduce_add_ps(acc));
  for (int64_t c = clo; c < end; c += 16) {
    const __mmask16 m = end - c >= 16 ? static_cast<__mmask16>(0xFFFF) : tail_mask(end - c);
    const __m512 g = _mm512_mul_ps(_mm512_maskz_loadu_ps(m, p + c), _mm512_sub_ps(_mm512_maskz_loadu_ps(m, d + c), delta));
    _mm512_mask_storeu_ps(d + c, m, g);
  }
  std::fill(d, d + clo, 0.0f);
  std::fill(d + end, d + width, 0.0f);
}

// ---- AVX2 + FMA fp32 bodies: the default wherever the CPU has them (every x86-64 CPU this project
// runs on, the same baseline as OPENBLAS_CORETYPE=Haswell and ATEN_CPU_CAPABILITY=avx2). They
// compute what the portable bodies compute in fp32, with sums in another order and exp by
// exp8 (relative error < 2e-7 against libm's expf).

#define CEC_AVX2 __attribute__((target("avx2,fma")))

// exp(x) for x <= 0 on 8 lanes, the same reduction and polynomial as exp16; lanes below -87 (and
// -inf) give exactly 0. 2^n is built in the exponent field (n >= -126: a normal float).
CEC_AVX2 inline __m256 exp8(__m256 x) {
  const __m256 lo = _mm256_set1_ps(-87.0f);
  const __m256 live = _mm256_cmp_ps(x, lo, _CMP_GE_OQ);
  x = _mm256_max_ps(x, lo);
  const __m256 n = _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(1.44269504088896341f)),
                                   _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m256 r = _mm256_fnmadd_ps(n, _mm256_set1_ps(0.693145751953125f), x);
  r = _mm256_fnmadd_ps(n, _mm256_set1_ps(1.428606765330187045e-06f), r);
  __m256 p = _mm256_set1_ps(1.0f / 720.0f);
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 120.0f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 24.0f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 6.0f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(0.5f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f));
  const __m256i e = _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127)), 23);
  return _mm256_and_ps(live, _mm256_mul_ps(p, _mm256_castsi256_ps(e)));
}

CEC_AVX2 inline float hsum8(__m256 v) {
  __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  s = _mm_add_ps(s, _mm_movehl_ps(s, s));
  s = _mm_add_ss(s, _mm_movehdup_ps(s));
  return _mm_cvtss_f32(s);
}

CEC_AVX2 inline float hmax8(__m256 v) {
  __m128 s = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  s = _mm_max_ps(s, _mm_movehl_ps(s, s));
  s = _mm_max_ss(s, _mm_movehdup_ps(s));
  return _mm_cvtss_f32(s);
}

// Lane mask of the first `rem` (0..8) lanes, for maskload / maskstore.
CEC_AVX2 inline __m256i lanes8(int64_t rem) {
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(rem)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}

#define CEC_AVX2_F16C __attribute__((target("avx2,fma,f16c")))

// 8 weights as floats: fp32 loaded, fp16 bit patterns widened (exactly) with vcvtph2ps.
CEC_AVX2_F16C inline __m256 load8(const float* p) { return _mm256_loadu_ps(p); }
CEC_AVX2_F16C inline __m256 load8(const uint16_t* p) {
  return _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}

// y_bo (+)= x_bi . w_oi^T + bias_o (then ReLU) with fp32 sums, W float (linear_f32) or fp16 bits
// (linear_f16); I % 8 == 0. Compiled for AVX2 + FMA + F16C: cpu_has_avx2() checks all three.
template <class W>
CEC_AVX2_F16C void linear_avx2(const W* w_oi, const float* bias_o, const float* x_bi, float* y_bo, int64_t B,
                               int64_t O, int64_t I, bool accumulate, bool relu) {
  constexpr int64_t kRows = 4;  // output rows at once: independent FMA chains, each x load reused
  auto finish = [&](float* y, int64_t o, float v) {
    if (bias_o) v += bias_o[o];
    if (accumulate) v += y[o];
    y[o] = relu ? std::max(v, 0.0f) : v;
  };
  int64_t o = 0;
  for (; o + kRows <= O; o += kRows) {
    const W* w = w_oi + o * I;
    for (int64_t b = 0; b < B; ++b) {
      const float* x = x_bi + b * I;
      __m256 acc[kRows][2];
      for (auto& a : acc) a[0] = a[1] = _mm256_setzero_ps();
      int64_t i = 0;
      for (; i + 16 <= I; i += 16) {
        const __m256 x0 = _mm256_loadu_ps(x + i), x1 = _mm256_loadu_ps(x + i + 8);
        for (int64_t r = 0; r < kRows; ++r) {
          acc[r][0] = _mm256_fmadd_ps(load8(w + r * I + i), x0, acc[r][0]);
          acc[r][1] = _mm256_fmadd_ps(load8(w + r * I + i + 8), x1, acc[r][1]);
        }
      }
      for (; i < I; i += 8) {
        const __m256 x0 = _mm256_loadu_ps(x + i);
        for (int64_t r = 0; r < kRows; ++r) acc[r][0] = _mm256_fmadd_ps(load8(w + r * I + i), x0, acc[r][0]);
      }
      for (int64_t r = 0; r < kRows; ++r) finish(y_bo + b * O, o + r, hsum8(_mm256_add_ps(acc[r][0], acc[r][1])));
    }
  }
  for (; o < O; ++o) {
    const W* w = w_oi + o * I;
    for (int64_t b = 0; b < B; ++b) {
      const float* x = x_bi + b * I;
      __m256 acc = _mm256_setzero_ps();
      for (int64_t i = 0; i < I; i += 8) acc = _mm256_fmadd_ps(load8(w + i), _mm256_loadu_ps(x + i), acc);
      finish(y_bo + b * O, o, hsum8(acc));
    }
  }
}

CEC_AVX2 void attend_ring_avx2(const float* q_d, const float* k_md, const float* v_md, const bool* valid_m,
                               const float* bias_hm, int64_t M, int64_t D, int64_t H, int64_t newest, float scale,
                               float* out_d, float* scratch_hm) {
  const int64_t dh = D / H, full = dh / 8, rem = dh % 8;
  const __m256i tm = lanes8(rem);
  const float neg_inf = -std::numeric_limits<float>::infinity();
  for (int64_t s = 0; s < M; ++s) {
    if (!valid_m[s]) {
      for (int64_t h = 0; h < H; ++h) scratch_hm[h * M + s] = neg_inf;
      continue;
    }
    const int64_t age = (newest - s + M) % M;
    const float* krow = k_md + s * D;
    for (int64_t h = 0; h < H; ++h) {
      const float* qh = q_d + h * dh;
      const float* kh = krow + h * dh;
      __m256 acc = _mm256_setzero_ps();
      for (int64_t j = 0; j < full; ++j) acc = _mm256_fmadd_ps(_mm256_loadu_ps(qh + 8 * j), _mm256_loadu_ps(kh + 8 * j), acc);
      if (rem)
        acc = _mm256_fmadd_ps(_mm256_maskload_ps(qh + 8 * full, tm), _mm256_maskload_ps(kh + 8 * full, tm), acc);
      scratch_hm[h * M + s] = hsum8(acc) * scale + bias_hm[h * M + age];
    }
  }
  // Softmax per head; invalid slots (-inf) become exactly 0.
  float inv[64];
  for (int64_t h = 0; h < H; ++h) {
    float* l = scratch_hm + h * M;
    float mx = neg_inf;
    for (int64_t s = 0; s < M; ++s) mx = std::max(mx, l[s]);
    const __m256 mxv = _mm256_set1_ps(mx);
    __m256 sum = _mm256_setzero_ps();
    int64_t s = 0;
    for (; s + 8 <= M; s += 8) {
      const __m256 e = exp8(_mm256_sub_ps(_mm256_loadu_ps(l + s), mxv));
      _mm256_storeu_ps(l + s, e);
      sum = _mm256_add_ps(sum, e);
    }
    float tail = 0;
    for (; s < M; ++s) {
      const float e = l[s] == neg_inf ? 0.0f : _mm256_cvtss_f32(exp8(_mm256_set1_ps(l[s] - mx)));
      l[s] = e;
      tail += e;
    }
    inv[h] = 1.0f / (hsum8(sum) + tail);
  }
  std::fill(out_d, out_d + D, 0.0f);
  for (int64_t s = 0; s < M; ++s) {
    if (!valid_m[s]) continue;
    const float* vrow = v_md + s * D;
    for (int64_t h = 0; h < H; ++h) {
      const __m256 p = _mm256_set1_ps(scratch_hm[h * M + s] * inv[h]);
      float* oh = out_d + h * dh;
      const float* vh = vrow + h * dh;
      for (int64_t j = 0; j < full; ++j)
        _mm256_storeu_ps(oh + 8 * j, _mm256_fmadd_ps(p, _mm256_loadu_ps(vh + 8 * j), _mm256_loadu_ps(oh + 8 * j)));
      if (rem)
        _mm256_maskstore_ps(oh + 8 * full, tm,
                            _mm256_fmadd_ps(p, _mm256_maskload_ps(vh + 8 * full, tm), _mm256_maskload_ps(oh + 8 * full, tm)));
    }
  }
}

CEC_AVX2 void rel_bias_avx2(const float* r_hn, const float* basis_nm, int64_t H, int64_t n, int64_t M, float* bias_hm) {
  for (int64_t h = 0; h < H; ++h) {
    float* out = bias_hm + h * M;
    for (int64_t d = 0; d < M; d += 8) {
      const __m256i m = lanes8(std::min<int64_t>(8, M - d));
      __m256 acc = _mm256_setzero_ps();
      for (int64_t k = 0; k < n; ++k)
        acc = _mm256_fmadd_ps(_mm256_set1_ps(r_hn[h * n + k]), _mm256_maskload_ps(basis_nm + k * M + d, m), acc);
      _mm256_maskstore_ps(out + d, m, acc);
    }
  }
}

CEC_AVX2 void softmax_band_row_avx2(float* s, const float* bias, int64_t clo, int64_t chi, int64_t width, float scale) {
  const __m256 sc = _mm256_set1_ps(scale);
  const __m256 neg_inf = _mm256_set1_ps(-std::numeric_limits<float>::infinity());
  const int64_t end = chi + 1;
  __m256 mx = neg_inf;
  for (int64_t c = clo; c < end; c += 8) {
    const __m256i m = lanes8(std::min<int64_t>(8, end - c));
    const __m256 z = _mm256_fmadd_ps(_mm256_maskload_ps(s + c, m), sc, _mm256_maskload_ps(bias + c, m));
    _mm256_maskstore_ps(s + c, m, z);
    mx = _mm256_max_ps(mx, _mm256_blendv_ps(neg_inf, z, _mm256_castsi256_ps(m)));
  }
  const __m256 mxv = _mm256_set1_ps(hmax8(mx));
  __m256 sum = _mm256_setzero_ps();
  for (int64_t c = clo; c < end; c += 8) {
    const __m256i m = lanes8(std::min<int64_t>(8, end - c));
    const __m256 e = _mm256_and_ps(_mm256_castsi256_ps(m), exp8(_mm256_sub_ps(_mm256_maskload_ps(s + c, m), mxv)));
    _mm256_maskstore_ps(s + c, m, e);
    sum = _mm256_add_ps(sum, e);
  }
  const __m256 inv = _mm256_set1_ps(1.0f / hsum8(sum));
  for (int64_t c = clo; c < end; c += 8) {
    const __m256i m = lanes8(std::min<int64_t>(8, end - c));
    _mm256_maskstore_ps(s + c, m, _mm256_mul_ps(_mm256_maskload_ps(s + c, m), inv));
  }
  std::fill(s, s + clo, 0.0f);
  std::fill(s + end, s + width, 0.0f);
}

CEC_AVX2 void softmax_band_row_backward_avx2(const float* p, float* d, int64_t clo, int64_t chi, int64_t width) {
  const int64_t end = chi + 1;
  __m256 acc = _mm256_setzero_ps();
  for (int64_t c = clo; c < end; c += 8) {
    const __m256i m = lanes8(std::min<int64_t>(8, end - c));
    acc = _mm256_fmadd_ps(_mm256_maskload_ps(p + c, m), _mm256_maskload_ps(d + c, m), acc);
  }
  const __m256 delta = _mm256_set1_ps(hsum8(acc));
  for (int64_t c = clo; c < end; c += 8) {
    const __m256i m = lanes8(std::min<int64_t>(8, end - c));
    const __m256 g = _mm256_mul_ps(_mm256_maskload_ps(p + c, m), _mm256_sub_ps(_mm256_maskload_ps(d + c, m), delta));
    _mm256_maskstore_ps(d + c, m, g);
  }
  std::fill(d, d + clo, 0.0f);
  std::fill(d + end, d + width, 0.0f);
}

void attend_ring_portable(const float* q_d, const float* k_md, const float* v_md, const bool* valid_m,
                          const float* bias_hm, int64_t M, int64_t D, int64_t H, int64_t newest, float scale,
                          float* out_d, float* scratch_hm) {
  const int64_t dh = D / H;
  std::fill(out_d, out_d + D, 0.0f);
  for (int64_t h = 0; h < H; ++h) {
    float* l = scratch_hm + h * M;
    float mx = -std::numeric_limits<float>::infinity();
    for (int64_t s = 0; s < M; ++s) {
      if (!valid_m[s]) continue;
      float dot = 0;
      for (int64_t j = 0; j < dh; ++j) dot += q_d[h * dh + j] * k_md[s * D + h * dh + j];
      l[s] = dot * scale + bias_hm[h * M + (newest - s + M) % M];
      mx = std::max(mx, l[s]);
    }
    float sum = 0;
    for (int64_t s = 0; s < M; ++s) {
      l[s] = valid_m[s] ? std::exp(l[s] - mx) : 0.0f;
      sum += l[s];
    }
    for (int64_t s = 0; s < M; ++s) {
      if (!valid_m[s]) continue;
      const float p = l[s] / sum;
      for (int64_t j = 0; j < dh; ++j) out_d[h * dh + j] += p * v_md[s * D + h * dh + j];
    }
  }
}

}  // namespace

namespace {
bool cpu_has_avx512() {
  static const bool ok = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                         __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
                         __builtin_cpu_supports("fma");  // F16C: on every CPU with AVX-512F (and clang 14
                                                         // does not take "f16c" here)
  return ok;
}
}  // namespace

bool has_avx512() {
  // Opt-in (CEC_FAST_KERNELS=1): the fp16 path's results differ from the fp32 path's.
  static const bool ok = core::fast_kernels_requested() && cpu_has_avx512();
  return ok;
}

bool fp16_linear_supported() {
  static const bool ok = cpu_has_avx512() || cpu_has_avx2();
  return ok;
}

bool fp16_step_enabled() {
  static const bool ok = core::fast_kernels_requested() && fp16_linear_supported();
  return ok;
}

namespace {
std::atomic<Fp32Isa>& isa_slot() {
  static std::atomic<Fp32Isa> isa{cpu_has_avx2() && !core::portable_kernels_requested() ? Fp32Isa::avx2
                                                                                          : Fp32Isa::portable};
  return isa;
}
bool use_avx2() { return isa_slot().load(std::memory_order_relaxed) == Fp32Isa::avx2; }
}  // namespace

bool cpu_has_avx2() {
  // F16C too (every CPU with AVX2 has it): the AVX2 matrix-vector body is compiled with it.
  static const bool ok =
      __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("f16c");
  return ok;
}

Fp32Isa fp32_isa() { return isa_slot().load(); }

Fp32Isa set_fp32_isa(Fp32Isa isa) {
  cec::check(isa != Fp32Isa::avx2 || cpu_has_avx2(), "set_fp32_isa: this CPU has no AVX2 + FMA");
  return isa_slot().exchange(isa);
}

const char* fp32_isa_name(Fp32Isa isa) { return isa == Fp32Isa::avx2 ? "avx2" : "portable"; }

void linear_f32(const float* w_oi, const float* bias_o, const float* x_bi, float* y_bo, int64_t B, int64_t O,
                int64_t I, bool accumulate, bool relu) {
  cec::check(use_avx2() && I % 8 == 0, "linear_f32 needs the AVX2 kernels and I % 8 == 0");
  linear_avx2(w_oi, bias_o, x_bi, y_bo, B, O, I, accumulate, relu);
}

void linear_f16(const uint16_t* w_oi, const float* bias_o, const float* x_bi, float* y_bo, int64_t B, int64_t O,
                int64_t I, bool accumulate, bool relu) {
  cec::check(fp16_linear_supported() && I % 16 == 0, "linear_f16 needs AVX-512 or AVX2 + F16C, and I % 16 == 0");
  if (cpu_has_avx512())
    linear_f16_avx512(w_oi, bias_o, x_bi, y_bo, B, O, I, accumulate, relu);
  else
    linear_avx2(w_oi, bias_o, x_bi, y_bo, B, O, I, accumulate, relu);
}

void layer_norm_row(const float* x_d, const float* gamma_d, const float* beta_d, float* y_d, int64_t D, float eps) {
  double mean = 0;
  for (int64_t i = 0; i < D; ++i) mean += x_d[i];
  mean /= static_cast<double>(D);
  double var = 0;
  for (int64_t i = 0; i < D; ++i) var += (x_d[i] - mean) * (x_d[i] - mean);
  var /= static_cast<double>(D);
  const float m = static_cast<float>(mean), inv = static_cast<float>(1.0 / std::sqrt(var + eps));
  for (int64_t i = 0; i < D; ++i) y_d[i] = (x_d[i] - m) * inv * gamma_d[i] + beta_d[i];
}

void rel_bias(const float* r_hn, const float* basis_nm, int64_t H, int64_t n, int64_t M, float* bias_hm) {
  if (has_avx512()) {
    rel_bias_avx512(r_hn, basis_nm, H, n, M, bias_hm);
    return;
  }
  if (use_avx2()) {
    rel_bias_avx2(r_hn, basis_nm, H, n, M, bias_hm);
    return;
  }
  for (int64_t h = 0; h < H; ++h)
    for (int64_t d = 0; d < M; ++d) {
      float acc = 0;
      for (int64_t k = 0; k < n; ++k) acc += r_hn[h * n + k] * basis_nm[k * M + d];
      bias_hm[h * M + d] = acc;
    }
}

void softmax_band_row(float* s, const float* bias, int64_t clo, int64_t chi, int64_t width, float scale) {
  if (has_avx512()) {
    softmax_band_row_avx512(s, bias, clo, chi, width, scale);
    return;
  }
  if (use_avx2()) {
    softmax_band_row_avx2(s, bias, clo, chi, width, scale);
    return;
  }
  float mx = -std::numeric_limits<float>::infinity();
  for (int64_t c = clo; c <= chi; ++c) {
    s[c] = s[c] * scale + bias[c];
    mx = std::max(mx, s[c]);
  }
  float sum = 0;
  for (int64_t c = clo; c <= chi; ++c) {
    s[c] = std::exp(s[c] - mx);
    sum += s[c];
  }
  for (int64_t c = clo; c <= chi; ++c) s[c] /= sum;
  std::fill(s, s + clo, 0.0f);
  std::fill(s + chi + 1, s + width, 0.0f);
}

void softmax_band_row_backward(const float* p, float* d, int64_t clo, int64_t chi, int64_t width) {
  if (has_avx512()) {
    softmax_band_row_backward_avx512(p, d, clo, chi, width);
    return;
  }
  if (use_avx2()) {
    softmax_band_row_backward_avx2(p, d, clo, chi, width);
    return;
  }
  float delta = 0;
  for (int64_t c = clo; c <= chi; ++c) delta += p[c] * d[c];
  for (int64_t c = clo; c <= chi; ++c) d[c] = p[c] * (d[c] - delta);
  std::fill(d, d + clo, 0.0f);
  std::fill(d + chi + 1, d + width, 0.0f);
}

void attend_ring(const float* q_d, const float* k_md, const float* v_md, const bool* valid_m, const float* bias_hm,
                 int64_t M, int64_t D, int64_t H, int64_t newest, float scale, float* out_d, float* scratch_hm) {
  cec::check(H <= 64, "attend_ring supports at most 64 heads");
  if (has_avx512())
    attend_ring_avx512(q_d, k_md, v_md, valid_m, bias_hm, M, D, H, newest, scale, out_d, scratch_hm);
  else if (use_avx2())
    attend_ring_avx2(q_d, k_md, v_md, valid_m, bias_hm, M, D, H, newest, scale, out_d, scratch_hm);
  else
    attend_ring_portable(q_d, k_md, v_md, valid_m, bias_hm, M, D, H, newest, scale, out_d, scratch_hm);
}

}  // namespace cec::models::kernels
