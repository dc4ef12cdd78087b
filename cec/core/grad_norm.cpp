// Thread-count-independent gradient norms (see grad_norm.h).
#include "cec/core/grad_norm.h"

#include <cmath>

namespace cec::core {

namespace {
// Rows of this many values: each row is reduced by one thread, and the row sums stay below ATen's
// grain (32,768 values, under which a reduction runs serially) up to 33M values per step.
constexpr int64_t kRow = 1024;
constexpr int64_t kSerial = 32768;

torch::Tensor fixed_order_sum(torch::Tensor v) {  // v: 1-D float64
  while (v.numel() > kSerial) {
    const int64_t rows = (v.numel() + kRow - 1) / kRow;
    v = torch::constant_pad_nd(v, {0, rows * kRow - v.numel()}, 0).view({rows, kRow}).sum(1);
  }
  return v.sum();
}
}  // namespace

double sum_of_squares(const torch::Tensor& t) {
  const torch::Tensor v = t.detach().reshape({-1}).to(torch::kFloat64);
  return fixed_order_sum(v * v).item<double>();
}

double clip_grad_norm(const std::vector<torch::Tensor>& params, double max_norm) {
  double total_sq = 0;
  for (const auto& p : params)
    if (p.grad().defined()) total_sq += sum_of_squares(p.grad());  // in parameter order
  const double total = std::sqrt(total_sq);
  if (!std::isfinite(max_norm) || !std::isfinite(total)) return total;
  const double coef = max_norm / (total + 1e-6);
  if (coef < 1) {
    torch::NoGradGuard no_grad;
    for (const auto& p : params)
      if (p.grad().defined()) p.grad().mul_(coef);
  }
  return total;
}

}  // namespace cec::core
