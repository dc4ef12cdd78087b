// metrics.csv: rows are flushed as written; a resumed run drops rows past its checkpoint and any
// row cut short by a kill.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "cec/core/fs.h"
#include "cec/train/metrics_log.h"
#include "test_paths.h"

using cec::train::MetricsLog;
using cec::train::MetricsRow;

namespace {
int count_lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }
}  // namespace

TEST_CASE("metrics rows are on disk as soon as they are appended, and resume trims them") {
  const std::string dir = std::string(CEC_BINARY_DIR) + "/test_tmp/train/metrics";
  std::filesystem::remove_all(dir);
  cec::core::ensure_dir(dir);
  const std::string path = dir + "/metrics.csv";
  {
    MetricsLog log(path, -1);
    for (int64_t s = 10; s <= 40; s += 10) {
      log.append(MetricsRow{s, 1.0 / s, 1e-4, 0.3, 1000.0, 0.1 * s});
      // Read back while the log is still open: nothing waits in a buffer.
      REQUIRE(count_lines(cec::core::read_text(path)) == 1 + s / 10);
    }
  }
  const std::string text = cec::core::read_text(path);
  REQUIRE(text.rfind(std::string(MetricsLog::kHeader) + "\n10,0.1,", 0) == 0);
  // A kill in the middle of a row leaves a partial line.
  std::ofstream(path, std::ios::app) << "50,0.02";
  {
    MetricsLog log(path, 30);
    log.append(MetricsRow{40, 0.5, 1e-4, 0.3, 1000.0, 4.0});
  }
  const std::string resumed = cec::core::read_text(path);
  REQUIRE(count_lines(resumed) == 5);
  REQUIRE(resumed.find("\n30,") != std::string::npos);
  REQUIRE(resumed.find("\n40,0.5,") != std::string::npos);
  REQUIRE(resumed.find("0.025") == std::string::npos);  // the old row 40 is gone
  REQUIRE(resumed.find("50,0.02") == std::string::npos);
}
