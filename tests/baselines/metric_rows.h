// The rows of a run's metrics.csv without the wall-time columns (samples_per_s, elapsed_s: the
// last two), for comparing an interrupted and resumed run with an uninterrupted one.
#pragma once
#include <sstream>
#include <string>
#include <vector>

#include "cec/core/fs.h"

namespace cec::test {

inline std::vector<std::string> metric_rows(const std::string& run_dir) {
  std::istringstream in(core::read_text(run_dir + "/metrics.csv"));
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) {
    for (int k = 0; k < 2; ++k) line = line.substr(0, line.rfind(','));
    rows.push_back(line);
  }
  return rows;
}

}  // namespace cec::test
