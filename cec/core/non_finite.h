// Where a per-step tensor first holds a NaN or inf, so that readers and writers of episodes can name
// the step (and element) in their errors; one search shared by cec/io and cec/data.
#pragma once
#include <torch/torch.h>

#include <cstdint>

namespace cec::core {

// The first non-finite value of a tensor [T, ...] in step order, then element order within a step.
struct NonFinite {
  int64_t step = -1;     // -1: every value is finite (or the tensor holds no floating values)
  int64_t element = -1;  // flat index of that value within the step t[step]
  bool nan = false;      // t[step] holds a NaN (otherwise its non-finite values are all inf)
  explicit operator bool() const { return step >= 0; }
};

// Nothing found for undefined, empty and non-floating tensors; t must have a time axis otherwise.
NonFinite first_non_finite(const torch::Tensor& t_steps);

}  // namespace cec::core
