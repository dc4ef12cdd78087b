// The run's metrics.csv: one row per logged step, appended and flushed as it is written, so a
// killed run keeps every row; a resumed run drops the rows written after its checkpoint.
#pragma once
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace cec::core {
class TensorboardWriter;
}

namespace cec::train {

struct MetricsRow {
  int64_t step = 0;  // optimiser steps done when the row was written
  double loss = 0, lr = 0, grad_norm = 0;
  double tokens_per_s = 0;  // valid (unpadded) steps trained per second since the previous row
  double elapsed_s = 0;     // wall time of the whole run, across resumes
  double val_loss = std::numeric_limits<double>::quiet_NaN();  // held-out NLL; NaN = not computed (empty field)
};

class MetricsLog {
 public:
  static constexpr const char* kHeader = "step,loss,lr,grad_norm,tokens_per_s,elapsed_s,val_loss";
  // Opens PATH for appending; rows with step > keep_up_to are removed first (keep_up_to < 0
  // starts a fresh file).
  MetricsLog(std::string path, int64_t keep_up_to) : MetricsLog(std::move(path), keep_up_to, kHeader) {}
  // The same file discipline for other columns (the baselines' per-method terms): `header` is the
  // comma-separated column names, the first of them "step"; a resumed file must have this header.
  MetricsLog(std::string path, int64_t keep_up_to, std::string header);
  ~MetricsLog();
  MetricsLog(const MetricsLog&) = delete;
  MetricsLog& operator=(const MetricsLog&) = delete;
  // Also writes each append()ed row as TensorBoard scalars (train/loss, train/lr, train/grad_norm,
  // train/tokens_per_s and train/val_loss when present; step = the row's step) into a new events
  // file of `dir`. The file starts with a restart mark after the kept rows, so that TensorBoard
  // drops the scalars an earlier file holds beyond them (the rows this constructor removed).
  void add_tensorboard(const std::string& dir);
  void append(const MetricsRow& row);
  // One row of a log with a custom header: step, then one value per further column (%.9g; NaN
  // leaves the field empty); with add_tensorboard, also the scalars train/<column> (NaN left out).
  void append_values(int64_t step, const std::vector<double>& values);
  const std::string& path() const { return path_; }

 private:
  void write_line(const std::string& line);

  std::string path_;
  std::string header_;
  int64_t keep_up_to_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<core::TensorboardWriter> tensorboard_;
};

}  // namespace cec::train
