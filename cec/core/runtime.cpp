// Process-wide runtime settings.
#include "cec/core/runtime.h"

#include <dlfcn.h>
#include <malloc.h>
#include <unistd.h>
#include <torch/torch.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

namespace cec::core {

namespace {
// openblas_set_num_threads when the BLAS behind LibTorch is OpenBLAS (looked up at run time, so
// other BLAS libraries simply have no such call).
void set_openblas_threads(int threads) {
  using Fn = void (*)(int);
  static const auto fn = reinterpret_cast<Fn>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (fn) fn(threads);
}
}  // namespace

void use_passive_openmp(char** argv) {
  bool changed = false;
  if (std::getenv("OMP_WAIT_POLICY") == nullptr) {
    ::setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    changed = true;
  }
  // The kernels of OpenBLAS, ATen and oneDNN, each picked per CPU at load time, fixed to AVX2 +
  // FMA ones where the CPU has them, unless the user set the variable (or oneDNN's older name).
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  auto pin = [&](const char* var, const char* value, const char* alias) {
    if (!avx2 || std::getenv(var) != nullptr || (alias != nullptr && std::getenv(alias) != nullptr)) return;
    ::setenv(var, value, 1);
    changed = true;
  };
  pin("OPENBLAS_CORETYPE", "Haswell", nullptr);
  // LibTorch's ATen picks its CPU kernels the same way (AVX2 or AVX-512).
  pin("ATEN_CPU_CAPABILITY", "avx2", nullptr);
  // And oneDNN (LibTorch's convolutions: the symbolic, IMPALA and ResNet encoders) by its own
  // CPU dispatch: AVX-512 kernels where the CPU has them round differently from the AVX2 ones
  // (an exported DT's logits moved 1.1e-5 on a Zen 4 EPYC, docs/reliability.md).
  pin("ONEDNN_MAX_CPU_ISA", "AVX2", "DNNL_MAX_CPU_ISA");
  if (!changed) return;
  ::execv("/proc/self/exe", argv);
  // exec failed (no /proc?): run on with the default policy.
}

bool fast_kernels_requested() {
  static const bool on = [] {
    const char* v = std::getenv("CEC_FAST_KERNELS");
    return v != nullptr && std::string(v) == "1";
  }();
  return on;
}

bool portable_kernels_requested() {
  static const bool on = [] {
    const char* v = std::getenv("CEC_PORTABLE_KERNELS");
    return v != nullptr && std::string(v) == "1";
  }();
  return on;
}

void init_runtime(int threads) {
  // Keep big blocks in the heap instead of returning them to the kernel: measured 130 ms -> 1.8 ms
  // for an elementwise op on a 16M-element tensor on this machine kind (2 cores, Debian's
  // LibTorch 1.13).
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
  // Those settings hold for the main arena only: a thread's own arena grows in 64 MB heaps, so a
  // block above that is mmapped and unmapped on free whatever the threshold, and page-faults anew
  // each time. One arena for every thread: the maze runner trains DT in two threads, whose
  // [16, 4, 600, 600] attention tensors (92 MB) made its updates 5x slower there (0.1 vs 0.5
  // steps/s on Irreversible Path; docs/benchmarks.md, "Big blocks in worker threads"). Set before any thread allocates;
  // a MALLOC_ARENA_MAX the user set is kept (glibc has read it already).
  if (std::getenv("MALLOC_ARENA_MAX") == nullptr) mallopt(M_ARENA_MAX, 1);
  if (threads <= 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  if (threads <= 0) threads = 1;
  torch::set_num_threads(threads);
  // OpenBLAS follows unless the user chose its pool size (OPENBLAS_NUM_THREADS).
  if (std::getenv("OPENBLAS_NUM_THREADS") == nullptr) set_openblas_threads(threads);
  static bool interop_set = false;
  if (!interop_set) {
    torch::set_num_interop_threads(1);
    interop_set = true;
  }
}

void set_compute_threads(int threads) {
  if (threads < 1) threads = 1;
  torch::set_num_threads(threads);
  set_openblas_threads(threads);
}

int compute_threads() { return torch::get_num_threads(); }

std::string onednn_cpu_isa() {
  // oneDNN's C API, looked up at run time like OpenBLAS's (a LibTorch without oneDNN has neither).
  using IsaFn = int (*)();
  using NameFn = const char* (*)(int);
  const auto isa = reinterpret_cast<IsaFn>(::dlsym(RTLD_DEFAULT, "dnnl_get_effective_cpu_isa"));
  const auto name = reinterpret_cast<NameFn>(::dlsym(RTLD_DEFAULT, "dnnl_cpu_isa2str"));
  if (isa == nullptr || name == nullptr) return "";
  const char* n = name(isa());
  return n ? n : "";
}

long long peak_rss_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
  }
  return -1;
}

}  // namespace cec::core
