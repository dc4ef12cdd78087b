// The runtime environment `cec` re-executes itself with: OpenBLAS's kernels fixed to Haswell's
// (AVX2 + FMA) unless the user chose, so that CPUs of one machine kind that differ in AVX-512 run
// the same matrix kernels (docs/reliability.md).
#include <catch2/catch.hpp>

#include "cli_run.h"

TEST_CASE("cec runs OpenBLAS with the Haswell kernels unless OPENBLAS_CORETYPE is set", "[cli]") {
  const auto fixed = cec::test::shell("OPENBLAS_VERBOSE=2 " + std::string(CEC_BINARY_DIR) + "/cec version");
  REQUIRE(fixed.code == 0);
  if (fixed.output.find("Core: ") == std::string::npos) {
    WARN("the BLAS behind LibTorch is not OpenBLAS (no OPENBLAS_VERBOSE output): nothing to check");
    return;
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
    WARN("this CPU has no AVX2 + FMA: the default is LibTorch's own choice");
    return;
  }
  CHECK_THAT(fixed.output, Catch::Contains("ATEN_CPU_CAPABILITY=avx2") && Catch::Contains("ATen CPU kernels: AVX2"));
  // The user's choice is kept.
  const auto chosen = cec::test::shell("ATEN_CPU_CAPABILITY=default " + std::string(CEC_BINARY_DIR) + "/cec version");
  REQUIRE(chosen.code == 0);
  CHECK_THAT(chosen.output, Catch::Contains("ATEN_CPU_CAPABILITY=default") && Catch::Contains("ATen CPU kernels: NO AVX"));
}
