// Results over training seeds: a method's score per seed (the mean over that seed's evaluation
// runs), their mean over seeds with a 95% Student-t interval, and paired differences (two methods'
// scores on the same seed, i.e. the same source data and evaluation seed, subtracted seed by seed).
// With n seeds the interval is mean +- t(0.975, n - 1) * s / sqrt(n), s the sample standard
// deviation (ddof 1); one seed has no interval (lo = hi = mean, `n` says so).
#pragma once
#include <string>
#include <vector>

namespace cec::eval {

struct SeedInterval {
  double mean = 0, lo = 0, hi = 0;
  int n = 0;  // seeds
  double half_width() const { return (hi - lo) / 2; }
};

// The 0.975 quantile of Student's t with `dof` >= 1 degrees of freedom (a table to 30, then the
// Cornish-Fisher expansion about the normal quantile, within 0.001 of the exact value).
double t_quantile_975(int dof);

// Mean over `values` (one per seed) and its 95% t-interval. Empty: n = 0, all zero.
SeedInterval interval_over_seeds(const std::vector<double>& values);

// The paired difference a[s] - b[s] over seeds (same length, same seed order), its mean and interval.
SeedInterval paired_difference(const std::vector<double>& a, const std::vector<double>& b, const std::string& what);

// "57.7 [43.1, 72.3]" in percent with one decimal (one seed: "57.7"); differences keep their sign
// ("+5.0 [-2.1, 12.1]") when `signed_mean`.
std::string format_interval_pct(const SeedInterval& s, bool signed_mean = false);

// Plain success by part of the test run: `parts` consecutive parts of each run's test episodes
// (as episodes.csv of an evaluation lists them), the success rate of each part over all runs.
// An input error names the file when it is missing or malformed.
std::vector<double> success_by_part(const std::string& episodes_csv, int parts);

}  // namespace cec::eval
