// Gradient clipping whose result does not depend on the thread count.
#pragma once
#include <torch/torch.h>

#include <vector>

namespace cec::core {

// The sum of t's squared elements, reduced in an order fixed by its size alone: squares summed in
// rows of 1024 (each row by one thread), then the row sums (recursively while there are more than
// ATen's serial grain). ATen reduces a large tensor to a scalar in one partial sum per thread, so
// torch::norm of a 331k-value weight rounded differently with 1 and 2 threads.
double sum_of_squares(const torch::Tensor& t);

// torch::nn::utils::clip_grad_norm_(params, max_norm, 2) with the same rule (total 2-norm over
// every defined gradient; when max_norm / (total + 1e-6) < 1 the gradients are scaled by it;
// returns the total before clipping; max_norm = infinity only measures) and a total reduced by
// sum_of_squares, so a training step is bitwise the same for any thread count.
double clip_grad_norm(const std::vector<torch::Tensor>& params, double max_norm);

}  // namespace cec::core
