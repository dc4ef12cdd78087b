// Process-wide runtime settings that decide speed and reproducibility: LibTorch thread counts and
// glibc allocator thresholds (large fresh tensors otherwise page-fault on every allocation).
#pragma once

namespace cec::core {

// Call once at program start, before any tensor work. threads <= 0 means all cores.
void init_runtime(int threads);

// Peak resident set size of this process in bytes (from /proc/self/status VmHWM).
long long peak_rss_bytes();

}  // namespace cec::core
