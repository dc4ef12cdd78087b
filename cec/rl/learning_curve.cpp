// Learning-curve PNG drawn with OpenCV primitives.
#include "cec/rl/learning_curve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cec/core/error.h"
#include "cec/core/fs.h"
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

namespace {

std::string fmt(double v) {
  char b[32];
  if (std::abs(v) >= 1e6) std::snprintf(b, sizeof b, "%.1fM", v / 1e6);
  else if (std::abs(v) >= 1e3) std::snprintf(b, sizeof b, "%.0fk", v / 1e3);
  else std::snprintf(b, sizeof b, "%.2g", v);
  return b;
}

void panel(cv::Mat& img, cv::Rect box, const std::vector<UpdateStats>& h, const std::vector<double>& y,
           double y_lo, double y_hi, const std::string& label) {
  const cv::Scalar axis(60, 60, 60), grid(225, 225, 225), line(180, 90, 20), level_line(80, 160, 80);
  const double x_hi = std::max<double>(1, double(h.back().frames));
  auto px = [&](double x) { return box.x + int(std::lround(x / x_hi * box.width)); };
  auto py = [&](double v) { return box.y + box.height - int(std::lround((v - y_lo) / (y_hi - y_lo) * box.height)); };
  for (int k = 0; k <= 4; ++k) {
    const double v = y_lo + (y_hi - y_lo) * k / 4;
    cv::line(img, {box.x, py(v)}, {box.x + box.width, py(v)}, grid, 1);
    cv::putText(img, fmt(v), {box.x - 48, py(v) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, axis, 1, cv::LINE_AA);
  }
  for (int k = 0; k <= 4; ++k) {
    const double x = x_hi * k / 4;
    cv::putText(img, fmt(x), {px(x) - 14, box.y + box.height + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, axis, 1, cv::LINE_AA);
  }
  for (size_t i = 1; i < h.size(); ++i)
    if (h[i].level != h[i - 1].level)
      cv::line(img, {px(double(h[i - 1].frames)), box.y}, {px(double(h[i - 1].frames)), box.y + box.height}, level_line, 1);
  cv::rectangle(img, box, axis, 1);
  bool have = false;
  cv::Point prev;
  for (size_t i = 0; i < h.size(); ++i) {
    if (std::isnan(y[i])) continue;
    const cv::Point p(px(double(h[i].frames)), py(std::clamp(y[i], y_lo, y_hi)));
    if (have) cv::line(img, prev, p, line, 2, cv::LINE_AA);
    prev = p, have = true;
  }
  cv::putText(img, label, {box.x + 6, box.y + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5, axis, 1, cv::LINE_AA);
}

}  // namespace

void plot_learning_curve(const std::vector<UpdateStats>& h, const std::string& png, const std::string& title) {
  check(!h.empty(), "plot_learning_curve: no updates to plot");
  const int window = std::max<int>(1, int(h.size()) / 40);
  const auto success = smooth_by_episodes(h, window, true);
  const auto ret = smooth_by_episodes(h, window, false);
  double r_lo = 0, r_hi = 1e-9;
  for (double v : ret)
    if (!std::isnan(v)) r_lo = std::min(r_lo, v), r_hi = std::max(r_hi, v);
  if (r_hi - r_lo < 1e-6) r_hi = r_lo + 1;
  cv::Mat img(560, 760, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title + ": learning curve", {70, 26}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
  panel(img, {70, 45, 660, 200}, h, success, 0, 1, "success rate");
  panel(img, {70, 300, 660, 200}, h, ret, r_lo, r_hi * 1.05, "episode return");
  cv::putText(img, "frames", {370, 545}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {60, 60, 60}, 1, cv::LINE_AA);
  std::vector<uchar> bytes;
  check(cv::imencode(".png", img, bytes), "plot_learning_curve: PNG encoding failed");
  core::atomic_write_text(png, std::string(bytes.begin(), bytes.end()));
}

}  // namespace cec::rl
