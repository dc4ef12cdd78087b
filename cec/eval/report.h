// Reports of evaluation results: the markdown table (method x success mean +- std over runs, with
// the run folders it came from) and a bar chart PNG.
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
// Bars of mean success with std whiskers; written atomically.
void write_bar_chart(const std::vector<MethodResult>& results, const std::string& title, const std::string& path);

}  // namespace cec::eval
