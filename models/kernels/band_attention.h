// Band-diagonal multi-head attention with a learned relative bias, as one autograd function:
// the training/chunk path of the Transformer-XL, done per (batch, head) with 2-D matrix products.
#pragma once
#include <torch/torch.h>

#include <cstdint>

namespace cec::models::kernels {

// Queries q_btd [B, T, D] attend to keys/values k_bLd, v_bLd [B, L = M + T, D] (M memory slots,
// then the chunk). Query i sits at key index M + i; it sees keys j with lo_bt[b][i] <= j <= M + i,
// where lo_bt (int64 [B, T]) >= i + 1 so at most M keys are visible (band of width M).
// Head h uses columns [h*dh, (h+1)*dh) of q/k/v and the n_basis coefficients
// rel_btn[b][i][h*n_basis ...] that mix the rows of basis_nm [n_basis, M] (column d = key offset
// M + i - j, 0 = self) into the logit bias. logit = q.k / dh + bias. Returns o_btd [B, T, D].
// Differentiable in q, k, v, rel and basis.
torch::Tensor band_attention(const torch::Tensor& q_btd, const torch::Tensor& k_bLd, const torch::Tensor& v_bLd,
                             const torch::Tensor& rel_btn, const torch::Tensor& basis_nm, const torch::Tensor& lo_bt,
                             int64_t heads);

}  // namespace cec::models::kernels
