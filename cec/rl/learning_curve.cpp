// Learning-curve PNG of a PPO run, drawn by gnuplot through cec/core/plot.h.
#include "cec/rl/learning_curve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/plot.h"
#include "cec/rl/ppo_learner.h"

namespace cec::rl {

std::vector<double> smooth_by_episodes(const std::vector<UpdateStats>& h, int window, bool success) {
  std::vector<double> out(h.size(), std::nan(""));
  for (size_t i = 0; i < h.size(); ++i) {
    double sum = 0, w = 0;
    for (size_t j = (i + 1 > size_t(window) ? i + 1 - window : 0); j <= i; ++j) {
      const double v = success ? h[j].success_rate : h[j].mean_return;
      sum += v * h[j].episodes;
      w += h[j].episodes;
    }
    if (w > 0) out[i] = sum / w;
  }
  return out;
}

std::vector<UpdateStats> read_metrics_csv(const std::string& path) {
  std::istringstream in(core::read_text(path));
  std::string line;
  std::getline(in, line);
  if (line != UpdateStats::csv_header()) fail_input(path, "line 1", "the header " + UpdateStats::csv_header(), line);
  std::vector<UpdateStats> out;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) {
      if (cell.empty()) {  // core::csv_number's NaN
        v.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      char* end = nullptr;
      v.push_back(std::strtod(cell.c_str(), &end));
      if (*end != 0) v.clear(), row.setstate(std::ios::failbit);
    }
    if (v.size() != UpdateStats::columns())
      fail_input(path, "line " + std::to_string(n), std::to_string(UpdateStats::columns()) + " numbers separated by commas",
                 line);
    out.push_back(UpdateStats::from_values(v.data()));
  }
  return out;
}

namespace {

// Episode-weighted success over the last `window` entries of `idx` (indices into h) at each of
// them, with the binomial standard error of that rate over the window's episodes (NaN: none).
void smooth_success(const std::vector<UpdateStats>& h, const std::vector<size_t>& idx, int window,
                    std::vector<double>& rate, std::vector<double>& se) {
  rate.assign(idx.size(), std::nan("")), se.assign(idx.size(), std::nan(""));
  for (size_t i = 0; i < idx.size(); ++i) {
    double sum = 0, n = 0;
    for (size_t j = (i + 1 > size_t(window) ? i + 1 - window : 0); j <= i; ++j)
      sum += h[idx[j]].success_rate * double(h[idx[j]].episodes), n += double(h[idx[j]].episodes);
    // A window not yet full (the first updates of a level) would plot the noise of a few episodes.
    if (n <= 0 || i + 1 < std::min<size_t>(size_t(window), idx.size())) continue;
    rate[i] = sum / n;
    se[i] = std::sqrt(std::max(0.0, rate[i] * (1 - rate[i])) / n);
  }
}

}  // namespace

void plot_learning_curve(const std::vector<UpdateStats>& h, const std::string& png, const std::string& title) {
  check(!h.empty(), "plot_learning_curve: no updates to plot");
  const int window = std::max<int>(1, int(h.size()) / 40);
  core::LineChart c;
  c.title = title + ": learning curve";
  c.x_label = "frames";
  c.y_label = "success % (smoothed, ± binomial s.e.)";
  c.y2_label = "mean episode return (smoothed)";
  c.x_min = 0, c.y_min = 0, c.y_max = 100;
  // One success series per curriculum level (its own colour and smoothing window), so a level
  // change is not blurred into the next level's first updates; one series when there is one level.
  std::vector<int> levels;
  for (const auto& s : h)
    if (std::find(levels.begin(), levels.end(), s.level) == levels.end()) levels.push_back(s.level);
  for (int level : levels) {
    std::vector<size_t> idx;
    for (size_t i = 0; i < h.size(); ++i)
      if (h[i].level == level) idx.push_back(i);
    std::vector<double> rate, se;
    smooth_success(h, idx, window, rate, se);
    char label[96];
    if (levels.size() == 1) std::snprintf(label, sizeof label, "success %%");
    else std::snprintf(label, sizeof label, "success %%, level %d (difficulty %.3g)", level, h[idx[0]].difficulty);
    core::LineChart::Series s{label, {}, {}, {}, false, false};
    for (size_t i = 0; i < idx.size(); ++i) {
      s.x.push_back(double(h[idx[i]].frames));
      s.y.push_back(100 * rate[i]);
      s.error.push_back(100 * se[i]);
    }
    c.series.push_back(std::move(s));
  }
  // The return, smoothed within each level too, its line broken between levels.
  core::LineChart::Series r{"mean return", {}, {}, {}, true, true};
  for (int level : levels) {
    std::vector<UpdateStats> part;
    for (const auto& s : h)
      if (s.level == level) part.push_back(s);
    const auto ret = smooth_by_episodes(part, window, false);
    if (!r.x.empty()) r.x.push_back(std::nan("")), r.y.push_back(std::nan(""));
    for (size_t i = 0; i < part.size(); ++i)
      if (i + 1 >= std::min<size_t>(size_t(window), part.size()))
        r.x.push_back(double(part[i].frames)), r.y.push_back(ret[i]);
  }
  // Return from 0 like success (lower only when shaping made it negative).
  c.y2_min = 0;
  for (double v : r.y)
    if (std::isfinite(v)) c.y2_min = std::min(c.y2_min, v);
  c.series.push_back(std::move(r));
  for (size_t i = 1; i < h.size(); ++i)
    if (h[i].level != h[i - 1].level) c.x_marks.push_back(double(h[i - 1].frames));
  core::write_chart(c, png);
}

}  // namespace cec::rl
