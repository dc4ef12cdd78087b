// Progress reporting for long work: a bar with rate and ETA on a terminal, plain periodic log
// lines otherwise (CI logs, files). In a distributed job (RANK set) only rank 0 prints.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace cec::core {

class Progress {
 public:
  // total <= 0: unknown total (no ETA). unit names what is counted ("steps", "episodes").
  Progress(std::string label, int64_t total, std::string unit = "steps");
  ~Progress();
  // Advances to `done` units; `extra` is shown after the rate (for example "loss 0.41").
  void update(int64_t done, const std::string& extra = "");
  void finish(const std::string& extra = "");

 private:
  void draw(bool final_line);
  std::string label_, unit_, extra_;
  int64_t total_, done_ = 0, start_done_ = -1;
  bool tty_, quiet_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace cec::core
