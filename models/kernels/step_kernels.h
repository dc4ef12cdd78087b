// Raw-pointer kernels of the Transformer-XL and their run-time choice of body (AVX-512, AVX2 + FMA,
// portable): fp32 and opt-in fp16-weight linear layers, layer norm, the relative bias and the
// attention of one query over a ring-buffer memory (one-step inference), and the band softmax row
// of training with its backward.
#pragma once
#include <cstdint>

namespace cec::models::kernels {

// True when the AVX-512 bodies are used: the CPU has them (checked once at run time) and
// CEC_FAST_KERNELS=1 asked for them (core::fast_kernels_requested).
bool has_avx512();

// The fp32 bodies in use where the fp16 AVX-512 path is not: avx2 (AVX2 + FMA + F16C; the default
// on a CPU that has them) or portable (CEC_PORTABLE_KERNELS=1, or no AVX2). Both compute the same fp32
// formulas; sums run in another order and exp is a polynomial (relative error < 2e-7), so results
// agree to rounding, not bit for bit (docs/transformer_xl.md).
enum class Fp32Isa { portable, avx2 };
bool cpu_has_avx2();
Fp32Isa fp32_isa();
const char* fp32_isa_name(Fp32Isa isa);
// Switches the fp32 bodies for the whole process (tests compare the two, benchmarks time both) and
// returns the previous choice; avx2 on a CPU without it is an error.
Fp32Isa set_fp32_isa(Fp32Isa isa);

// y_bo (+)= x_bi . w_oi^T + bias_o in fp32 (then ReLU): one pass over the weights for all B rows,
// no packing (the batch-1 step's linear layers). Needs fp32_isa() == avx2 and I % 8 == 0.
void linear_f32(const float* w_oi, const float* bias_o, const float* x_bi, float* y_bo, int64_t B, int64_t O,
                int64_t I, bool accumulate, bool relu);

// The fp16 weight path of step(): linear_f16 runs on this CPU (AVX-512, or AVX2 + FMA + F16C), and
// step() uses it at batch < 8 only when CEC_FAST_KERNELS=1 asks (its weights round to fp16).
bool fp16_linear_supported();
bool fp16_step_enabled();

// y_bo (+)= x_bi . w_oi^T + bias_o, optionally followed by ReLU; w holds IEEE fp16 bit patterns,
// sums in fp32. Needs fp16_linear_supported() and I % 16 == 0 (AVX-512 body where the CPU has it,
// else AVX2 + F16C). bias may be null. accumulate adds to y (before the ReLU).
void linear_f16(const uint16_t* w_oi, const float* bias_o, const float* x_bi, float* y_bo, int64_t B, int64_t O,
                int64_t I, bool accumulate, bool relu);

// y = LayerNorm(x) over D features with affine gamma/beta (eps as torch::nn::LayerNorm).
void layer_norm_row(const float* x_d, const float* gamma_d, const float* beta_d, float* y_d, int64_t D, float eps);

// bias_hm[h * M + d] = sum_n r_hn[h * n + k] * basis_nm[k * M + d]: the relative bias of every head
// at every age d from the query's basis coefficients.
void rel_bias(const float* r_hn, const float* basis_nm, int64_t H, int64_t n, int64_t M, float* bias_hm);

// One query q_d (all heads) against M ring slots k_md / v_md (row stride D). valid_m marks the
// attendable slots; bias_hm[h * M + age] is the relative bias at that age, where the age of slot s
// is (newest - s) mod M. logit = q.k * scale + bias. Writes out_d; scratch_hm holds H * M floats.
void attend_ring(const float* q_d, const float* k_md, const float* v_md, const bool* valid_m, const float* bias_hm,
                 int64_t M, int64_t D, int64_t H, int64_t newest, float scale, float* out_d, float* scratch_hm);

// In place over s[0, width): s[c] <- softmax over c in [clo, chi] of (s[c] * scale + bias[c]),
// exactly 0 outside that range (the band softmax of kernels::band_attention, float rows).
void softmax_band_row(float* s, const float* bias, int64_t clo, int64_t chi, int64_t width, float scale);

// Backward of softmax_band_row in place: d[c] <- p[c] * (d[c] - sum_c' p[c'] d[c']) over
// [clo, chi], 0 elsewhere in [0, width); d holds dL/dp on entry and dL/dlogit on exit.
void softmax_band_row_backward(const float* p, float* d, int64_t clo, int64_t chi, int64_t width);

}  // namespace cec::models::kernels
