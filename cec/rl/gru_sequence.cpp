// The GRU recurrence of a chunk as one autograd function (cec/rl/gru_sequence.h).
//
// Forward, per step t (hp = masked previous state, gi = the step's input products):
//   hp = h_{t-1} * keep_t;  gh = hp W_hh^T + b_hh
//   r = sigmoid(gi_r + gh_r);  z = sigmoid(gi_z + gh_z);  n = tanh(gi_n + r * gh_n)
//   h_t = n + z * (hp - n)              (= (1 - z) n + z hp, GRUCell's update)
// Backward, t = T-1..0, with g = dL/dh_t (from the output and from step t+1):
//   dn = g (1 - z);  dz = g (hp - n);  da_n = dn (1 - n^2);  da_z = dz z (1 - z)
//   da_r = da_n gh_n r (1 - r);  dgi = [da_r, da_z, da_n];  dgh = [da_r, da_z, da_n r]
//   dhp = g z + dgh W_hh;  dL/dh_{t-1} = dhp * keep_t
// and after the loop dW_hh = sum_t dgh_t^T hp_t, db_hh = sum_t dgh_t (one product, one sum).
#include "cec/rl/gru_sequence.h"

#include <cmath>

#include "cec/core/error.h"

namespace cec::rl {
namespace {

template <class S>
inline S sigmoid(S a) {
  return S(1) / (S(1) + std::exp(-a));
}

class GruRecurrence : public torch::autograd::Function<GruRecurrence> {
 public:
  // gi_tng [T, N, 3H] = x W_ih^T + b_ih; returns h_tnh [T, N, H].
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, torch::Tensor gi, torch::Tensor h0,
                               torch::Tensor keep, torch::Tensor w_hh, torch::Tensor b_hh) {
    gi = gi.contiguous();
    h0 = h0.contiguous();
    keep = keep.to(gi.scalar_type()).contiguous();
    b_hh = b_hh.contiguous();
    const int64_t T = gi.size(0), N = gi.size(1), H = h0.size(1);
    const auto w_hh_t = w_hh.t();
    auto h = torch::empty({T, N, H}, gi.options());
    auto hp = torch::empty({T, N, H}, gi.options());       // masked previous states
    auto gh = torch::empty({T, N, 3 * H}, gi.options());   // hp W_hh^T + b_hh
    auto gates = torch::empty({T, N, 3 * H}, gi.options());  // r, z, n
    AT_DISPATCH_FLOATING_TYPES(gi.scalar_type(), "gru_sequence_forward", [&] {
      const scalar_t* kp = keep.data_ptr<scalar_t>();
      const scalar_t* bp = b_hh.data_ptr<scalar_t>();
      for (int64_t t = 0; t < T; ++t) {
        const scalar_t* prev = t == 0 ? h0.data_ptr<scalar_t>() : h.data_ptr<scalar_t>() + (t - 1) * N * H;
        scalar_t* hpt = hp.data_ptr<scalar_t>() + t * N * H;
        for (int64_t n = 0; n < N; ++n) {
          const scalar_t k = kp[t * N + n];
          for (int64_t j = 0; j < H; ++j) hpt[n * H + j] = prev[n * H + j] * k;
        }
        auto ght_tensor = gh[t];
        at::mm_out(ght_tensor, hp[t], w_hh_t);
        scalar_t* ght = ght_tensor.data_ptr<scalar_t>();
        const scalar_t* git = gi.data_ptr<scalar_t>() + t * N * 3 * H;
        scalar_t* gt = gates.data_ptr<scalar_t>() + t * N * 3 * H;
        scalar_t* ht = h.data_ptr<scalar_t>() + t * N * H;
        for (int64_t n = 0; n < N; ++n) {
          scalar_t* ghr = ght + n * 3 * H;
          const scalar_t* gir = git + n * 3 * H;
          scalar_t* gr = gt + n * 3 * H;
          for (int64_t j = 0; j < 3 * H; ++j) ghr[j] += bp[j];
          for (int64_t j = 0; j < H; ++j) {
            const scalar_t r = sigmoid(gir[j] + ghr[j]);
            const scalar_t z = sigmoid(gir[H + j] + ghr[H + j]);
            const scalar_t c = std::tanh(gir[2 * H + j] + r * ghr[2 * H + j]);
            const scalar_t p = hpt[n * H + j];
            gr[j] = r, gr[H + j] = z, gr[2 * H + j] = c;
            ht[n * H + j] = c + z * (p - c);
          }
        }
      }
    });
    ctx->save_for_backward({keep, w_hh, hp, gh, gates});
    return h;
  }

  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grad_outputs) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &keep = saved[0], &w_hh = saved[1], &hp = saved[2], &gh = saved[3], &gates = saved[4];
    const auto dh = grad_outputs[0].contiguous();
    const int64_t T = hp.size(0), N = hp.size(1), H = hp.size(2);
    auto dgi = torch::empty({T, N, 3 * H}, hp.options());
    auto dgh = torch::empty({T, N, 3 * H}, hp.options());
    auto g = torch::zeros({N, H}, hp.options());      // dL/dh_t from the steps after t
    auto back = torch::empty({N, H}, hp.options());   // dgh_t W_hh
    AT_DISPATCH_FLOATING_TYPES(hp.scalar_type(), "gru_sequence_backward", [&] {
      const scalar_t* kp = keep.data_ptr<scalar_t>();
      scalar_t* gp = g.data_ptr<scalar_t>();
      const scalar_t* bkp = back.data_ptr<scalar_t>();
      for (int64_t t = T - 1; t >= 0; --t) {
        const scalar_t* dht = dh.data_ptr<scalar_t>() + t * N * H;
        const scalar_t* hpt = hp.data_ptr<scalar_t>() + t * N * H;
        const scalar_t* ght = gh.data_ptr<scalar_t>() + t * N * 3 * H;
        const scalar_t* gt = gates.data_ptr<scalar_t>() + t * N * 3 * H;
        scalar_t* dgit = dgi.data_ptr<scalar_t>() + t * N * 3 * H;
        scalar_t* dght = dgh.data_ptr<scalar_t>() + t * N * 3 * H;
        for (int64_t n = 0; n < N; ++n) {
          const scalar_t* gr = gt + n * 3 * H;
          const scalar_t* ghr = ght + n * 3 * H;
          scalar_t* dgir = dgit + n * 3 * H;
          scalar_t* dghr = dght + n * 3 * H;
          for (int64_t j = 0; j < H; ++j) {
            const int64_t i = n * H + j;
            const scalar_t gg = gp[i] + dht[i];
            const scalar_t r = gr[j], z = gr[H + j], c = gr[2 * H + j];
            const scalar_t da_n = gg * (scalar_t(1) - z) * (scalar_t(1) - c * c);
            const scalar_t da_z = gg * (hpt[i] - c) * z * (scalar_t(1) - z);
            const scalar_t da_r = da_n * ghr[2 * H + j] * r * (scalar_t(1) - r);
            dgir[j] = da_r, dgir[H + j] = da_z, dgir[2 * H + j] = da_n;
            dghr[j] = da_r, dghr[H + j] = da_z, dghr[2 * H + j] = da_n * r;
            gp[i] = gg * z;  // the direct path h_t <- hp; the path through gh is added below
          }
        }
        at::mm_out(back, dgh[t], w_hh);
        for (int64_t n = 0; n < N; ++n) {
          const scalar_t k = kp[t * N + n];
          for (int64_t j = 0; j < H; ++j) gp[n * H + j] = (gp[n * H + j] + bkp[n * H + j]) * k;
        }
      }
    });
    const auto dgh2 = dgh.view({T * N, 3 * H});
    auto dw_hh = torch::mm(dgh2.t(), hp.view({T * N, H}));
    auto db_hh = dgh2.sum(0);
    return {dgi, g, torch::Tensor(), dw_hh, db_hh};
  }
};

}  // namespace

torch::Tensor gru_sequence(const torch::Tensor& x_tnf, const torch::Tensor& h0_nh, const torch::Tensor& keep_tn,
                           const torch::Tensor& w_ih, const torch::Tensor& w_hh, const torch::Tensor& b_ih,
                           const torch::Tensor& b_hh) {
  const int64_t T = x_tnf.size(0), N = x_tnf.size(1), F = x_tnf.size(2), H = h0_nh.size(1);
  check(x_tnf.dim() == 3 && h0_nh.dim() == 2 && h0_nh.size(0) == N && keep_tn.dim() == 2 && keep_tn.size(0) == T &&
            keep_tn.size(1) == N && w_ih.sizes() == torch::IntArrayRef{3 * H, F} &&
            w_hh.sizes() == torch::IntArrayRef{3 * H, H} && b_ih.numel() == 3 * H && b_hh.numel() == 3 * H,
        "gru_sequence: x [T, N, F], h0 [N, H], keep [T, N], w_ih [3H, F], w_hh [3H, H], b [3H] disagree");
  check(x_tnf.device().is_cpu(), "gru_sequence: CPU tensors only");
  const auto gi = torch::addmm(b_ih, x_tnf.reshape({T * N, F}), w_ih.t()).view({T, N, 3 * H});
  return GruRecurrence::apply(gi, h0_nh.to(gi.scalar_type()), keep_tn.detach(), w_hh, b_hh);
}

}  // namespace cec::rl
