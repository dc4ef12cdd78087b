// The runtime environment `cec` re-executes itself with: OpenBLAS's, ATen's and oneDNN's kernels
// fixed to AVX2 + FMA ones unless the user chose, so that CPUs of one machine kind that differ in
// AVX-512 run the same kernels (docs/reliability.md).
#include <catch2/catch.hpp>

#include "cli_run.h"
#include "skip.h"

TEST_CASE("cec runs OpenBLAS with the Haswell kernels unless OPENBLAS_CORETYPE is set", "[cli]") {
  const auto fixed = cec::test::shell("OPENBLAS_VERBOSE=2 " + std::string(CEC_BINARY_DIR) + "/cec version");
  REQUIRE(fixed.code == 0);
  if (fixed.output.find("Core: ") == std::string::npos) {
    CEC_SKIP("machine", "the BLAS behind LibTorch is not OpenBLAS (no OPENBLAS_VERBOSE output): nothing to check");
  }
  // The first line is the load before the re-exec (the CPU's own core), the last the one that runs.
  const std::string last = fixed.output.substr(fixed.output.rfind("Core: "));
  CHECK_THAT(last, Catch::StartsWith("Core: Haswell"));
  const auto chosen =
      cec::test::shell("OPENBLAS_CORETYPE=Zen OPENBLAS_VERBOSE=2 " + std::string(CEC_BINARY_DIR) + "/cec version");
  REQUIRE(chosen.code == 0);
  CHECK_THAT(chosen.output.substr(chosen.output.rfind("Core: ")), Catch::StartsWith("Core: Zen"));
}

TEST_CASE("cec runs LibTorch's ATen with the AVX2 kernels unless ATEN_CPU_CAPABILITY is set", "[cli]") {
  // What LibTorch itself reports (at::show_config's "CPU capability usage"), printed by `cec version`.
  const auto fixed = cec::test::shell(std::string(CEC_BINARY_DIR) + "/cec version");
  REQUIRE(fixed.code == 0);
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    CEC_SKIP("machine", "this CPU has no AVX2 + FMA: the default is LibTorch's own choice");
  }
  CHECK_THAT(fixed.output, Catch::Contains("ATEN_CPU_CAPABILITY=avx2") && Catch::Contains("ATen CPU kernels: AVX2"));
  // The user's choice is kept.
  const auto chosen = cec::test::shell("ATEN_CPU_CAPABILITY=default " + std::string(CEC_BINARY_DIR) + "/cec version");
  REQUIRE(chosen.code == 0);
  CHECK_THAT(chosen.output, Catch::Contains("ATEN_CPU_CAPABILITY=default") && Catch::Contains("ATen CPU kernels: NO AVX"));
}

TEST_CASE("cec runs oneDNN (LibTorch's convolutions) with its AVX2 kernels unless ONEDNN_MAX_CPU_ISA is set", "[cli]") {
  // oneDNN's own report (dnnl_get_effective_cpu_isa), printed by `cec version`. On a CPU with
  // AVX-512 the unpinned default is an AVX-512 ISA, which rounds differently.
  const auto fixed = cec::test::shell(std::string(CEC_BINARY_DIR) + "/cec version");
  REQUIRE(fixed.code == 0);
  if (fixed.output.find("oneDNN CPU ISA: ") == std::string::npos) {
    CEC_SKIP("machine", "this LibTorch has no oneDNN: nothing to check");
  }
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    CEC_SKIP("machine", "this CPU has no AVX2 + FMA: the default is oneDNN's own choice");
  }
  CHECK_THAT(fixed.output, Catch::Contains("ONEDNN_MAX_CPU_ISA=AVX2") && Catch::Contains("oneDNN CPU ISA: cpu_isa_avx2\n"));
  // The user's choice is kept.
  const auto chosen = cec::test::shell("ONEDNN_MAX_CPU_ISA=SSE41 " + std::string(CEC_BINARY_DIR) + "/cec version");
  REQUIRE(chosen.code == 0);
  CHECK_THAT(chosen.output, Catch::Contains("ONEDNN_MAX_CPU_ISA=SSE41") && Catch::Contains("oneDNN CPU ISA: cpu_isa_sse41"));
}
