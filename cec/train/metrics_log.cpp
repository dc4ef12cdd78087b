// The run's metrics.csv.
#include "cec/train/metrics_log.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

#include "cec/core/error.h"
#include "cec/core/fs.h"

namespace cec::train {

MetricsLog::MetricsLog(std::string path, int64_t keep_up_to) : path_(std::move(path)) {
  std::string kept = std::string(kHeader) + "\n";
  if (keep_up_to >= 0 && core::file_exists(path_)) {
    std::istringstream in(core::read_text(path_));
    std::string line;
    std::getline(in, line);
    if (line != kHeader) fail_input(path_, "header", kHeader, "'" + line + "'");
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      long long step = -1;
      // A row cut short by a kill has no newline-terminated successor; it is kept only if whole.
      if (std::sscanf(line.c_str(), "%lld,", &step) != 1 || std::count(line.begin(), line.end(), ',') != 6) continue;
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

void MetricsLog::append(const MetricsRow& r) {
  char val[32] = "";
  if (!std::isnan(r.val_loss)) std::snprintf(val, sizeof val, "%.9g", r.val_loss);
  std::fprintf(file_, "%lld,%.9g,%.9g,%.9g,%.6g,%.3f,%s\n", static_cast<long long>(r.step), r.loss, r.lr, r.grad_norm,
               r.tokens_per_s, r.elapsed_s, val);
  if (std::fflush(file_) != 0) throw Error(path_ + ": write failed: " + std::strerror(errno));
}

}  // namespace cec::train
