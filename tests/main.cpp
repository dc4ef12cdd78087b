// Catch2 entry point shared by every test binary; pins LibTorch to a fixed thread count so that
// results are reproducible and two test binaries can share the machine's two cores.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include "cec/core/runtime.h"

int main(int argc, char** argv) {
  cec::core::use_passive_openmp(argv);
  cec::core::init_runtime(1);
  return Catch::Session().run(argc, argv);
}
