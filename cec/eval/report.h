// Reports of evaluation results: the markdown table (method x success mean +- std over runs, with
// the run folders it came from), a bar chart PNG, and the grouped bar chart of `cec report`.
#pragma once
#include <string>
#include <vector>

#include "cec/eval/metrics.h"

namespace cec::eval {

struct MethodResult {
  std::string method;
  MeanStd score;  // sliding-window score, fractions in [0, 1]
  int runs = 0;
  std::string source;  // run folder or checkpoint the numbers came from
  MeanStd plain{-1, 0};  // plain success over the test episodes; mean < 0 = not measured ("-")
  // The score the paper reports for this method (EvalPolicy::scored_by_window): the sliding-window
  // maximum (in-context methods) or the plain success rate (oracles, baselines).
  bool scored_by_window = true;
  const MeanStd& paper_score() const { return scored_by_window || plain.mean < 0 ? score : plain; }
};

// "| Method | Score % (paper's rule) | Rule | Success % (sliding window) | Plain success % | Runs |
// Source |" (each mean ± std over runs) and one row per method; the first score is the one the
// paper reports for that method, and Rule says which it is ("window" or "plain").
std::string markdown_table(const std::vector<MethodResult>& results);
// Bars of mean success % with std error bars and the value above each bar; a gnuplot chart
// (cec/core/plot.h): PATH and its script PATH minus .png plus .gp, written atomically.
void write_bar_chart(const std::vector<MethodResult>& results, const std::string& title, const std::string& path);

// A grouped bar chart (`cec report`): one group of bars per table column, one bar per series (table
// row) in each group, std whiskers, an optional marker per bar (the paper's number) and a legend.
struct BarSeries {
  std::string label;
  std::vector<double> value;      // per group; NaN = no bar
  std::vector<double> std;        // per group (may be empty); NaN or <= 0 = no whisker
  std::vector<double> reference;  // per group (may be empty); NaN = no marker
};
struct GroupedBarChart {
  std::string title;
  std::vector<std::string> groups;
  std::vector<BarSeries> series;
  // true: values are fractions drawn on a 0-100 % axis; false: ratios on a 0..max axis (at least 1).
  bool percent = true;
  std::string reference_label = "paper";  // legend entry of the markers (shown when any is set)
};
struct ChartSize {
  int width = 0, height = 0;
};
// The picture's size: width max(640, 120 + G * (max(S * 18, 60) + 40)), height 420 + 20 * legend
// entries (legend entries: S, plus one when any marker is set; the legend is one column under the
// plot). Ratio charts draw a dashed grey line at 1.
ChartSize grouped_bar_chart_size(size_t groups, size_t series, bool markers);
// Written atomically as a PNG through gnuplot (cec/core/plot.h), its script beside it (.gp).
void write_grouped_bar_chart(const GroupedBarChart& chart, const std::string& path);

}  // namespace cec::eval
