// Reports of evaluation results.
#include "cec/eval/report.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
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

void write_bar_chart(const std::vector<MethodResult>& results, const std::string& title, const std::string& path) {
  const int bar_w = 70, gap = 30, left = 60, top = 50, plot_h = 300, bottom = 120;
  const int n = static_cast<int>(results.size());
  const int width = std::max(400, left + n * (bar_w + gap) + gap);
  cv::Mat img(top + plot_h + bottom, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto y_of = [&](double frac) { return top + static_cast<int>((1.0 - std::clamp(frac, 0.0, 1.0)) * plot_h); };
  for (int pct = 0; pct <= 100; pct += 20) {
    const int y = y_of(pct / 100.0);
    cv::line(img, {left, y}, {width - 10, y}, cv::Scalar(225, 225, 225), 1);
    cv::putText(img, std::to_string(pct), {10, y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1);
  }
  cv::putText(img, title, {left, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1);
  for (int i = 0; i < n; ++i) {
    const auto& r = results[i];
    const int x0 = left + gap + i * (bar_w + gap);
    cv::rectangle(img, {x0, y_of(r.score.mean)}, {x0 + bar_w, y_of(0)}, cv::Scalar(180, 120, 40), cv::FILLED);
    const int xc = x0 + bar_w / 2;
    cv::line(img, {xc, y_of(r.score.mean - r.score.std)}, {xc, y_of(r.score.mean + r.score.std)}, cv::Scalar(0, 0, 0), 2);
    char value[32];
    std::snprintf(value, sizeof value, "%.1f", 100 * r.score.mean);
    cv::putText(img, value, {x0 + 10, y_of(r.score.mean) - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1);
    // Method names, wrapped at spaces so long names stay under their bar.
    std::string line, word;
    int y = top + plot_h + 20;
    for (size_t c = 0; c <= r.method.size(); ++c) {
      if (c == r.method.size() || r.method[c] == ' ') {
        if (!line.empty() && (line.size() + word.size()) > 11) {
          cv::putText(img, line, {x0 - 10, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1);
          y += 16;
          line.clear();
        }
        line += (line.empty() ? "" : " ") + word;
        word.clear();
      } else {
        word += r.method[c];
      }
    }
    if (!line.empty()) cv::putText(img, line, {x0 - 10, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1);
  }
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png)) throw Error(path + ": PNG encoding failed");
  core::atomic_write_text(path, std::string(png.begin(), png.end()));
}

}  // namespace cec::eval
