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
};

// "| Method | Success % (sliding window) | Plain success % | Runs | Source |" (each mean ± std over
// runs) and one row per method.
std::string markdown_table(const std::vector<MethodResult>& results);
// Bars of mean success with std whiskers; written atomically.
void write_bar_chart(const std::vector<MethodResult>& results, const std::string& title, const std::string& path);

}  // namespace cec::eval
