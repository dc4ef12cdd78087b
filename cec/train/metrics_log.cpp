// The run's metrics.csv.
#include "cec/train/metrics_log.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

#include "cec/core/csv.h"
#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/tensorboard.h"

namespace cec::train {

MetricsLog::MetricsLog(std::string path, int64_t keep_up_to, std::string header)
    : path_(std::move(path)), header_(std::move(header)), keep_up_to_(keep_up_to) {
  const auto commas = std::count(header_.begin(), header_.end(), ',');
  std::string kept = header_ + "\n";
  if (keep_up_to >= 0 && core::file_exists(path_)) {
    std::istringstream in(core::read_text(path_));
    std::string line;
    std::getline(in, line);
    if (line != header_) fail_input(path_, "header", header_, "'" + line + "'");
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      long long step = -1;
      // A row cut short by a kill has no newline-terminated successor; it is kept only if whole.
      if (std::sscanf(line.c_str(), "%lld,", &step) != 1 || std::count(line.begin(), line.end(), ',') != commas) continue;
      if (step <= keep_up_to) kept += line + "\n";
    }
  }
  core::atomic_write_text(path_, kept);
  file_ = std::fopen(path_.c_str(), "a");
  if (!file_) throw Error(path_ + ": cannot open for appending: " + std::strerror(errno));
}

MetricsLog::~MetricsLog() {
  if (file_) std::fclose(file_);
}

void MetricsLog::add_tensorboard(const std::string& dir) {
  tensorboard_ = std::make_unique<core::TensorboardWriter>(dir);
  // As the csv: only the rows up to keep_up_to stay (none for a fresh log).
  tensorboard_->restart(keep_up_to_ < 0 ? 0 : keep_up_to_ + 1);
}

void MetricsLog::write_line(const std::string& line) {
  if (std::fputs(line.c_str(), file_) < 0 || std::fflush(file_) != 0)
    throw Error(path_ + ": write failed: " + std::strerror(errno));
}

void MetricsLog::append(const MetricsRow& r) {
  std::string line = std::to_string(r.step);
  for (const double v : {r.loss, r.lr, r.grad_norm, r.tokens_per_s, r.elapsed_s, r.val_loss})
    line += "," + core::csv_number(v);
  write_line(line + "\n");
  if (!tensorboard_) return;
  std::vector<std::pair<std::string, double>> scalars = {
      {"train/loss", r.loss}, {"train/lr", r.lr}, {"train/grad_norm", r.grad_norm}, {"train/tokens_per_s", r.tokens_per_s}};
  if (!std::isnan(r.val_loss)) scalars.emplace_back("train/val_loss", r.val_loss);
  tensorboard_->scalars(r.step, scalars);
}

void MetricsLog::append_values(int64_t step, const std::vector<double>& values) {
  const auto columns = std::count(header_.begin(), header_.end(), ',');
  check(static_cast<int64_t>(values.size()) == columns,
        path_ + ": " + std::to_string(values.size()) + " values for the " + std::to_string(columns) + " columns after step");
  std::string line = std::to_string(step);
  for (const double v : values) line += "," + core::csv_number(v);
  write_line(line + "\n");
  if (!tensorboard_) return;
  // train/<column> for every column after "step" (the header's names), NaN fields left out.
  std::vector<std::pair<std::string, double>> scalars;
  size_t from = header_.find(',');
  for (const double v : values) {
    const size_t to = header_.find(',', from + 1);
    const std::string column = header_.substr(from + 1, to == std::string::npos ? std::string::npos : to - from - 1);
    if (!std::isnan(v)) scalars.emplace_back("train/" + column, v);
    from = to;
  }
  tensorboard_->scalars(step, scalars);
}

}  // namespace cec::train
