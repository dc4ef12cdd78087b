// Reports of evaluation results.
#include "cec/eval/report.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cec/core/error.h"
#include "cec/core/fs.h"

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

namespace {

// The vertical axis of a bar plot: values in [0, y_max] from y = top + height (0) up to y = top.
struct Axis {
  int left, right, top, height;
  double y_max;
  int y(double v) const { return top + static_cast<int>((1.0 - std::clamp(v / y_max, 0.0, 1.0)) * height); }
};

// Horizontal grid lines with their labels at 5 equal steps: percent ("0".."100") or ratios.
void draw_grid(cv::Mat& img, const Axis& axis, bool percent) {
  for (int k = 0; k <= 5; ++k) {
    const double v = axis.y_max * k / 5;
    const int y = axis.y(v);
    cv::line(img, {axis.left, y}, {axis.right, y}, cv::Scalar(225, 225, 225), 1);
    char label[32];
    if (percent) std::snprintf(label, sizeof label, "%d", static_cast<int>(std::lround(100 * v)));
    else std::snprintf(label, sizeof label, "%.1f", v);
    cv::putText(img, label, {10, y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1);
  }
}

// A vertical std whisker at x around `mean`.
void draw_whisker(cv::Mat& img, const Axis& axis, int x, double mean, double std) {
  cv::line(img, {x, axis.y(mean - std)}, {x, axis.y(mean + std)}, cv::Scalar(0, 0, 0), 2);
}

// `text` from (x, y) down, wrapped at spaces into lines of at most `max_chars` characters (a
// longer word keeps its own line), 16 pixels apart; centre_width > 0 centres each line in
// [x, x + centre_width].
void draw_wrapped(cv::Mat& img, const std::string& text, int x, int y, size_t max_chars, int centre_width = 0) {
  const auto put = [&](const std::string& line) {
    int at = x;
    if (centre_width > 0) {
      int baseline = 0;
      const cv::Size size = cv::getTextSize(line, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &baseline);
      at = x + std::max(0, (centre_width - size.width) / 2);
    }
    cv::putText(img, line, {at, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1);
    y += 16;
  };
  std::string line, word;
  for (size_t c = 0; c <= text.size(); ++c) {
    if (c == text.size() || text[c] == ' ') {
      if (!line.empty() && (line.size() + word.size()) > max_chars) {
        put(line);
        line.clear();
      }
      line += (line.empty() ? "" : " ") + word;
      word.clear();
    } else {
      word += text[c];
    }
  }
  if (!line.empty()) put(line);
}

void write_png(const cv::Mat& img, const std::string& path) {
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png)) throw Error(path + ": PNG encoding failed");
  core::atomic_write_text(path, std::string(png.begin(), png.end()));
}

const cv::Scalar kBarColour(180, 120, 40);

// Bar colours of the series of a grouped chart (BGR), repeating after the last.
cv::Scalar series_colour(size_t i) {
  static const cv::Scalar palette[] = {kBarColour,      {40, 130, 230},  {60, 160, 60},   {50, 50, 200},
                                       {170, 90, 150},  {90, 120, 140},  {190, 120, 230}, {128, 128, 128},
                                       {40, 180, 180},  {200, 190, 40},  {110, 30, 60},   {0, 200, 255},
                                       {30, 90, 30},    {230, 170, 170}, {20, 20, 20},    {150, 220, 150}};
  return palette[i % (sizeof palette / sizeof palette[0])];
}

const cv::Scalar kMarkerColour(0, 0, 160);

}  // namespace

void write_bar_chart(const std::vector<MethodResult>& results, const std::string& title, const std::string& path) {
  const int bar_w = 70, gap = 30, left = 60, top = 50, plot_h = 300, bottom = 120;
  const int n = static_cast<int>(results.size());
  const int width = std::max(400, left + n * (bar_w + gap) + gap);
  cv::Mat img(top + plot_h + bottom, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const Axis axis{left, width - 10, top, plot_h, 1.0};
  draw_grid(img, axis, true);
  cv::putText(img, title, {left, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1);
  for (int i = 0; i < n; ++i) {
    const auto& r = results[i];
    const int x0 = left + gap + i * (bar_w + gap);
    cv::rectangle(img, {x0, axis.y(r.score.mean)}, {x0 + bar_w, axis.y(0)}, kBarColour, cv::FILLED);
    draw_whisker(img, axis, x0 + bar_w / 2, r.score.mean, r.score.std);
    char value[32];
    std::snprintf(value, sizeof value, "%.1f", 100 * r.score.mean);
    cv::putText(img, value, {x0 + 10, axis.y(r.score.mean) - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0),
                1);
    // Method names, wrapped at spaces so long names stay under their bar.
    draw_wrapped(img, r.method, x0 - 10, top + plot_h + 20, 11);
  }
  write_png(img, path);
}

namespace {
// Grouped chart layout (pixels): bar width, minimum group width, gap between groups, plot origin
// and height, the band of group labels under the plot, one legend row.
const int kGroupBarW = 16, kGroupMinW = 48, kGroupGap = 40, kGroupLeft = 60, kGroupTop = 50, kGroupPlotH = 300,
          kGroupLabels = 60, kLegendRow = 18;
}  // namespace

ChartSize grouped_bar_chart_size(size_t groups, size_t series, bool markers) {
  const int g = static_cast<int>(groups), s = static_cast<int>(series);
  ChartSize size;
  size.width = std::max(480, kGroupLeft + kGroupGap + g * (std::max(s * kGroupBarW, kGroupMinW) + kGroupGap));
  size.height = kGroupTop + kGroupPlotH + kGroupLabels + kLegendRow * (s + (markers ? 1 : 0)) + 10;
  return size;
}

void write_grouped_bar_chart(const GroupedBarChart& chart, const std::string& path) {
  const size_t n_groups = chart.groups.size(), n_series = chart.series.size();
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
  const ChartSize size = grouped_bar_chart_size(n_groups, n_series, markers);
  cv::Mat img(size.height, size.width, CV_8UC3, cv::Scalar(255, 255, 255));
  // Percent: 0-100 %; ratios: up to the next multiple of 0.5 above every bar and whisker.
  const double y_max = chart.percent ? 1.0 : std::ceil(top_value / 0.5 - 1e-9) * 0.5;
  const Axis axis{kGroupLeft, size.width - 10, kGroupTop, kGroupPlotH, y_max};
  draw_grid(img, axis, chart.percent);
  if (!chart.percent) cv::line(img, {axis.left, axis.y(1.0)}, {axis.right, axis.y(1.0)}, cv::Scalar(150, 150, 150), 1);
  // The title, smaller when it would not fit.
  int baseline = 0;
  const int title_w = cv::getTextSize(chart.title, cv::FONT_HERSHEY_SIMPLEX, 0.6, 1, &baseline).width;
  const double title_scale = std::min(0.6, 0.6 * (size.width - kGroupLeft - 10) / std::max(1, title_w));
  cv::putText(img, chart.title, {kGroupLeft, 30}, cv::FONT_HERSHEY_SIMPLEX, title_scale, cv::Scalar(0, 0, 0), 1);
  const int bars_w = static_cast<int>(n_series) * kGroupBarW, group_w = std::max(bars_w, kGroupMinW);
  for (size_t g = 0; g < n_groups; ++g) {
    const int gx = kGroupLeft + kGroupGap + static_cast<int>(g) * (group_w + kGroupGap);
    for (size_t i = 0; i < n_series; ++i) {
      const auto& s = chart.series[i];
      const int x0 = gx + (group_w - bars_w) / 2 + static_cast<int>(i) * kGroupBarW;
      const double v = at(s.value, g), sd = at(s.std, g), ref = at(s.reference, g);
      if (std::isfinite(v)) {
        cv::rectangle(img, {x0 + 1, axis.y(v)}, {x0 + kGroupBarW - 2, axis.y(0)}, series_colour(i), cv::FILLED);
        if (std::isfinite(sd) && sd > 0) draw_whisker(img, axis, x0 + kGroupBarW / 2, v, sd);
      }
      if (std::isfinite(ref)) {
        cv::line(img, {x0, axis.y(ref)}, {x0 + kGroupBarW - 1, axis.y(ref)}, kMarkerColour, 2);
        cv::circle(img, {x0 + kGroupBarW / 2, axis.y(ref)}, 3, kMarkerColour, cv::FILLED);
      }
    }
    const size_t chars = static_cast<size_t>(std::max(8, (group_w + kGroupGap) / 8));
    draw_wrapped(img, chart.groups[g], gx - kGroupGap / 4, kGroupTop + kGroupPlotH + 20, chars,
                 group_w + kGroupGap / 2);
  }
  // The legend: one row per series, then the marker.
  int y = kGroupTop + kGroupPlotH + kGroupLabels + 4;
  for (size_t i = 0; i < n_series; ++i, y += kLegendRow) {
    cv::rectangle(img, {kGroupLeft, y}, {kGroupLeft + 24, y + 11}, series_colour(i), cv::FILLED);
    cv::putText(img, chart.series[i].label, {kGroupLeft + 32, y + 10}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1);
  }
  if (markers) {
    cv::line(img, {kGroupLeft, y + 6}, {kGroupLeft + 24, y + 6}, kMarkerColour, 2);
    cv::circle(img, {kGroupLeft + 12, y + 6}, 3, kMarkerColour, cv::FILLED);
    cv::putText(img, chart.reference_label, {kGroupLeft + 32, y + 10}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1);
  }
  write_png(img, path);
}

}  // namespace cec::eval
