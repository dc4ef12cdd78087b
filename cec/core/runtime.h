// Process-wide runtime settings that decide speed and reproducibility: LibTorch thread counts and
// glibc allocator thresholds (large fresh tensors otherwise page-fault on every allocation).
#pragma once

#include <string>

namespace cec::core {

// First thing in main(): LibTorch's OpenMP threads spin-wait between parallel regions by default,
// and on a 2-core machine shared with env worker threads or another process that spinning made
// PPO 13x slower (measured: 76 vs 977 frames/s, docs/benchmarks.md). libgomp reads its wait
// policy only when it is loaded, so unless OMP_WAIT_POLICY is already set this sets it to PASSIVE
// and re-executes the program with the same arguments (once; a failed exec just goes on).
// The same re-exec fixes OpenBLAS's kernels (read at load time too): OPENBLAS_CORETYPE=Haswell
// (AVX2 + FMA) unless set, so that machines of one kind whose CPUs differ in AVX-512 (AMD Zen 3 vs
// Zen 4) run the same matrix kernels and round alike (docs/reliability.md, determinism); and
// LibTorch's ATen kernels likewise: ATEN_CPU_CAPABILITY=avx2 unless set, and oneDNN's (LibTorch's
// convolutions): ONEDNN_MAX_CPU_ISA=AVX2 unless it or DNNL_MAX_CPU_ISA is set (`cec version`
// prints them).
void use_passive_openmp(char** argv);

// Whether the AVX-512 fp16 fast path of TransformerXL::step may be used: only with
// CEC_FAST_KERNELS=1 (and a CPU that has it), since its fp16 weights round differently from the
// portable fp32 path every CPU runs, which made results depend on the machine.
bool fast_kernels_requested();

// CEC_PORTABLE_KERNELS=1: the Transformer-XL's own kernels run their portable C++ bodies instead
// of the AVX2 + FMA ones (models/kernels/step_kernels.h), e.g. to compare the two.
bool portable_kernels_requested();

// Call once at program start, before any tensor work. threads <= 0 means all cores.
void init_runtime(int threads);

// LibTorch's intra-op threads and OpenBLAS's own thread pool, together (OpenBLAS's pthread build
// ignores LibTorch's setting). Two computations side by side on 2 cores each need 1: with OpenBLAS
// at 2 threads, two trainers calling sgemm at once spin in its thread server (sched_yield) and ran
// 10x slower than one after the other (measured: 0.35 vs about 3.5 steps/s, docs/quickstart.md).
void set_compute_threads(int threads);
int compute_threads();

// The CPU ISA oneDNN dispatches to in this process ("cpu_isa_avx2", "cpu_isa_avx512_core_bf16",
// ...), or "" when LibTorch has no oneDNN.
std::string onednn_cpu_isa();

// Peak resident set size of this process in bytes (from /proc/self/status VmHWM).
long long peak_rss_bytes();

}  // namespace cec::core
