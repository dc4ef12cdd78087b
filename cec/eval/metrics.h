// The paper's evaluation metric: a run's score is the highest success rate over sliding windows of
// a quarter of its test episodes; a method's result is the mean and std of run scores.
#pragma once
#include <vector>

namespace cec::eval {

// Width of the sliding window for n test episodes: n / 4 (integer division), at least 1.
int window_width(int n_test_episodes);

// Maximum, over every window of `width` consecutive episodes, of the fraction of successes.
// An empty list scores 0. width is clamped to [1, successes.size()].
double max_window_success(const std::vector<bool>& successes, int width);

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  // population standard deviation (numpy's default, ddof = 0)
};
MeanStd mean_std(const std::vector<double>& values);

}  // namespace cec::eval
