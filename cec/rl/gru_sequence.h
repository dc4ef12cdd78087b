// The GRU of the PPO actor-critic run over a whole chunk of time steps as one autograd function:
// the input products of every step in one matrix product, then the recurrence with a hand-written
// forward and backward (one small matrix product per step each way, the gates in plain loops),
// instead of a torch::nn::GRUCell call per step with its autograd graph.
#pragma once
#include <torch/torch.h>

namespace cec::rl {

// h_t = GRUCell(x_t, h_{t-1} * keep_t) for t = 0..T-1 (h_{-1} = h0), with torch::nn::GRUCell's
// weights and gate order (r, z, n): x_tnf [T, N, F], h0_nh [N, H], keep_tn [T, N] (0 where an
// episode starts, else 1; no gradient), w_ih [3H, F], w_hh [3H, H], b_ih, b_hh [3H].
// Returns every state h_tnh [T, N, H]; differentiable in x, h0 and the four weights.
// float or double; CPU.
torch::Tensor gru_sequence(const torch::Tensor& x_tnf, const torch::Tensor& h0_nh, const torch::Tensor& keep_tn,
                           const torch::Tensor& w_ih, const torch::Tensor& w_hh, const torch::Tensor& b_ih,
                           const torch::Tensor& b_hh);

}  // namespace cec::rl
