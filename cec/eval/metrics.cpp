// The paper's evaluation metric.
#include "cec/eval/metrics.h"

#include <algorithm>
#include <cmath>

namespace cec::eval {

int window_width(int n_test_episodes) { return std::max(1, n_test_episodes / 4); }

double max_window_success(const std::vector<bool>& successes, int width) {
  const int n = static_cast<int>(successes.size());
  if (n == 0) return 0.0;
  width = std::clamp(width, 1, n);
  int in_window = 0;
  for (int i = 0; i < width; ++i) in_window += successes[i];
  int best = in_window;
  for (int i = width; i < n; ++i) {
    in_window += successes[i] - successes[i - width];
    best = std::max(best, in_window);
  }
  return static_cast<double>(best) / width;
}

MeanStd mean_std(const std::vector<double>& values) {
  MeanStd r;
  if (values.empty()) return r;
  for (double v : values) r.mean += v;
  r.mean /= values.size();
  for (double v : values) r.std += (v - r.mean) * (v - r.mean);
  r.std = std::sqrt(r.std / values.size());
  return r;
}

}  // namespace cec::eval
