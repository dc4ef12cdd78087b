// The NaN/inf search: one reduction for the common all-finite case, the position only on failure.
#include "cec/core/non_finite.h"

namespace cec::core {

NonFinite first_non_finite(const torch::Tensor& t_steps) {
  NonFinite out;
  if (!t_steps.defined() || !t_steps.is_floating_point() || t_steps.numel() == 0) return out;
  const torch::Tensor bad_tn = torch::isfinite(t_steps).logical_not().reshape({t_steps.size(0), -1});
  if (!bad_tn.any().item<bool>()) return out;
  const torch::Tensor first = bad_tn.nonzero()[0];
  out.step = first[0].item<int64_t>();
  out.element = first[1].item<int64_t>();
  out.nan = t_steps[out.step].isnan().any().item<bool>();
  return out;
}

}  // namespace cec::core
