// The curricular sequence sampler.
#include "curricula/sequence_sampler.h"

#include <algorithm>
#include <numeric>

#include "cec/core/error.h"

namespace cec::curricula {

SequenceSampler::SequenceSampler(std::vector<int64_t> level_sizes, std::vector<std::string> level_names,
                                 SamplerOptions options, const std::string& where)
    : sizes_(std::move(level_sizes)), options_(options) {
  if (sizes_.empty()) fail_input(where, "levels", "at least one level", "none");
  if (options_.c_min < 1) fail_input(where, "c_min", "at least 1 episode per level", std::to_string(options_.c_min));
  if (options_.c_max < options_.c_min)
    fail_input(where, "c_max", "c_max >= c_min (" + std::to_string(options_.c_min) + ")",
               std::to_string(options_.c_max));
  if (options_.window_stride < 0)
    fail_input(where, "window_stride", "an integer >= 0 (0 or 1: windows start anywhere)",
               std::to_string(options_.window_stride));
  if (options_.window_stride > 1 && !options_.consecutive)
    fail_input(where, "window_stride", "consecutive: true (a stride places consecutive windows)", "consecutive: false");
  if (options_.window_stride > 1 && options_.c_max > options_.window_stride)
    fail_input(where, "c_max", "at most window_stride = " + std::to_string(options_.window_stride) +
                                   " (a window must fit in its block)",
               std::to_string(options_.c_max));
  shared_hi_ = options_.c_max;
  for (size_t l = 0; l < sizes_.size(); ++l) {
    const std::string name = l < level_names.size() ? " '" + level_names[l] + "'" : "";
    if (sizes_[l] < options_.c_min)
      fail_input(where, "level " + std::to_string(l + 1) + name,
                 "at least c_min = " + std::to_string(options_.c_min) + " episodes",
                 std::to_string(sizes_[l]) + " episodes");
    shared_hi_ = std::min(shared_hi_, sizes_[l]);
  }
}

std::pair<int64_t, int64_t> SequenceSampler::c_range(int level) const {
  if (options_.shared_c) return {options_.c_min, shared_hi_};
  return {options_.c_min, std::min(options_.c_max, sizes_.at(level))};
}

std::vector<PlannedEpisode> SequenceSampler::sample(core::Rng& rng) const {
  return sample_with([&rng](int64_t lo, int64_t hi) { return rng.uniform_int(lo, hi); });
}

std::vector<PlannedEpisode> SequenceSampler::sample_with(const std::function<int64_t(int64_t, int64_t)>& draw) const {
  std::vector<PlannedEpisode> plan;
  auto checked = [&](int64_t lo, int64_t hi) {
    const int64_t v = draw(lo, hi);
    check(v >= lo && v <= hi, "SequenceSampler: a draw outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  };
  const int64_t shared = options_.shared_c ? checked(options_.c_min, shared_hi_) : 0;
  for (int l = 0; l < num_levels(); ++l) {
    const auto [lo, hi] = c_range(l);
    const int64_t c = options_.shared_c ? shared : checked(lo, hi);
    const int64_t n = sizes_[l];
    if (options_.consecutive) {
      const int64_t stride = std::max<int64_t>(1, options_.window_stride);
      const int64_t start = stride * checked(0, (options_.clip_at_end ? n - 1 : n - c) / stride);
      for (int64_t i = start; i < std::min(n, start + c); ++i) plan.push_back({l, i});
    } else {
      // Partial Fisher-Yates: the first c entries are a uniform c-subset; sorted to keep level order.
      std::vector<int64_t> idx(n);
      std::iota(idx.begin(), idx.end(), 0);
      for (int64_t i = 0; i < c; ++i) std::swap(idx[i], idx[checked(i, n - 1)]);
      std::sort(idx.begin(), idx.begin() + c);
      for (int64_t i = 0; i < c; ++i) plan.push_back({l, idx[i]});
    }
  }
  return plan;
}

}  // namespace cec::curricula
