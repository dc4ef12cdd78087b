// Reports of evaluation results.
#include "cec/eval/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cec/core/error.h"
#include "cec/core/plot.h"

namespace cec::eval {

std::string markdown_table(const std::vector<MethodResult>& results) {
  std::string out =
      "| Method | Score % (paper's rule, mean ± std) | Rule | Success % (sliding window, mean ± std) | "
      "Plain success % (mean ± std) | Runs | Source |\n"
      "|---|---|---|---|---|---|---|\n";
  char row[1024], plain[64];
  for (const auto& r : results) {
    if (r.plain.mean < 0) std::snprintf(plain, sizeof plain, "-");
    else std::snprintf(plain, sizeof plain, "%.1f ± %.1f", 100 * r.plain.mean, 100 * r.plain.std);
    const MeanStd& paper = r.paper_score();
    const bool window = &paper == &r.score;
    std::snprintf(row, sizeof row, "| %s | %.1f ± %.1f | %s | %.1f ± %.1f | %s | %d | %s |\n", r.method.c_str(),
                  100 * paper.mean, 100 * paper.std, window ? "window" : "plain", 100 * r.score.mean,
                  100 * r.score.std, plain, r.runs, r.source.c_str());
    out += row;
  }
  return out;
}

void write_bar_chart(const std::vector<MethodResult>& results, const std::string& title, const std::string& path) {
  core::BarChart c;
  c.title = title;
  c.y_label = "success % (mean ± std over runs)";
  c.value_labels = true;
  c.width = std::max(640, 120 + static_cast<int>(results.size()) * 110);
  c.height = 480;
  c.series.push_back({"success %", {}, {}, {}});
  for (const auto& r : results) {
    c.groups.push_back(r.method);
    c.series[0].value.push_back(100 * r.score.mean);
    c.series[0].error.push_back(100 * r.score.std);
  }
  core::write_chart(c, path);
}

namespace {
// Grouped chart layout (pixels): bar width, minimum group width, gap between groups, the margins
// around the plot (title, axes, group labels), one legend row.
const int kGroupBarW = 18, kGroupMinW = 60, kGroupGap = 40, kGroupMargin = 120, kGroupMinWidth = 640,
          kGroupPlotH = 420, kLegendRow = 20;
}  // namespace

ChartSize grouped_bar_chart_size(size_t groups, size_t series, bool markers) {
  const int g = static_cast<int>(groups), s = static_cast<int>(series);
  ChartSize size;
  size.width = std::max(kGroupMinWidth, kGroupMargin + g * (std::max(s * kGroupBarW, kGroupMinW) + kGroupGap));
  size.height = kGroupPlotH + kLegendRow * (s + (markers ? 1 : 0));
  return size;
}

void write_grouped_bar_chart(const GroupedBarChart& chart, const std::string& path) {
  const size_t n_groups = chart.groups.size();
  const auto at = [](const std::vector<double>& v, size_t g) { return g < v.size() ? v[g] : std::nan(""); };
  bool markers = false;
  double top_value = 1.0;
  for (const auto& s : chart.series) {
    check(s.value.size() == n_groups, "grouped bar chart: series '" + s.label + "' needs one value per group");
    for (size_t g = 0; g < n_groups; ++g) {
      const double v = at(s.value, g), sd = at(s.std, g), ref = at(s.reference, g);
      if (std::isfinite(v)) top_value = std::max(top_value, v + (std::isfinite(sd) && sd > 0 ? sd : 0.0));
      if (std::isfinite(ref)) markers = true, top_value = std::max(top_value, ref);
    }
  }
  const ChartSize size = grouped_bar_chart_size(n_groups, chart.series.size(), markers);
  core::BarChart c;
  c.title = chart.title;
  c.groups = chart.groups;
  c.width = size.width, c.height = size.height;
  c.reference_label = chart.reference_label;
  // Percent: 0-100 %; ratios: up to the next multiple of 0.5 above every bar and whisker, a line at 1.
  const double scale = chart.percent ? 100.0 : 1.0;
  c.y_max = chart.percent ? 100.0 : std::ceil(top_value / 0.5 - 1e-9) * 0.5;
  c.y_label = chart.percent ? "success % (mean ± std)" : "ratio (mean ± std)";
  if (!chart.percent) c.hline = 1.0;
  for (const auto& s : chart.series) {
    core::BarChart::Series b{s.label, {}, {}, {}};
    for (size_t g = 0; g < n_groups; ++g) {
      b.value.push_back(scale * at(s.value, g));
      b.error.push_back(scale * at(s.std, g));
      b.reference.push_back(scale * at(s.reference, g));
    }
    c.series.push_back(std::move(b));
  }
  core::write_chart(c, path);
}

}  // namespace cec::eval
