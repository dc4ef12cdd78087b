// Progress reporting for long work.
#include "cec/core/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace cec::core {

namespace {
// In a distributed job (RANK set) only rank 0 draws, so N ranks do not print N bars.
bool quiet_rank() {
  const char* rank = std::getenv("RANK");
  return rank && std::string(rank) != "0";
}

std::string format_seconds(double s) {
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}
}  // namespace

Progress::Progress(std::string label, int64_t total, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), tty_(::isatty(STDERR_FILENO)),
      quiet_(quiet_rank()) {
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() {
  if (!finished_ && tty_ && !quiet_ && done_ > 0) std::fputc('\n', stderr);
}

void Progress::update(int64_t done, const std::string& extra) {
  if (start_done_ < 0) start_done_ = done_;
  done_ = done;
  extra_ = extra;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if (since >= (tty_ ? 0.2 : 30.0)) {
    last_draw_ = now;
    draw(false);
  }
}

void Progress::finish(const std::string& extra) {
  if (!extra.empty()) extra_ = extra;
  draw(true);
  finished_ = true;
}

void Progress::draw(bool final_line) {
  if (quiet_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? (done_ - std::max<int64_t>(start_done_, 0)) / elapsed : 0.0;
  std::string eta = "?";
  if (total_ > 0 && rate > 0) eta = format_seconds((total_ - done_) / rate);
  char head[256];
  if (total_ > 0)
    std::snprintf(head, sizeof head, "%s %lld/%lld %s", label_.c_str(), (long long)done_, (long long)total_,
                  unit_.c_str());
  else
    std::snprintf(head, sizeof head, "%s %lld %s", label_.c_str(), (long long)done_, unit_.c_str());
  char tail[256];
  std::snprintf(tail, sizeof tail, "%.1f %s/s, elapsed %s, eta %s%s%s", rate, unit_.c_str(),
                format_seconds(elapsed).c_str(), eta.c_str(), extra_.empty() ? "" : ", ", extra_.c_str());
  if (tty_) {
    std::string bar;
    if (total_ > 0) {
      const int width = 24;
      const int filled = static_cast<int>(width * std::min<double>(1.0, double(done_) / total_));
      bar = "[" + std::string(filled, '#') + std::string(width - filled, '.') + "] ";
    }
    std::fprintf(stderr, "\r\033[K%s%s | %s", bar.c_str(), head, tail);
    if (final_line) std::fputc('\n', stderr);
  } else {
    std::fprintf(stderr, "%s | %s\n", head, tail);
  }
  std::fflush(stderr);
}

}  // namespace cec::core
