// One libFuzzer binary per reader (fuzz/readers.h): CEC_FUZZ_READER names it at compile time.
// A finding prints what escaped and aborts, so libFuzzer keeps the input (build-fuzz/findings/).
#include <cstdio>
#include <cstdlib>

#include "fuzz_util.h"
#include "readers.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cec::fuzz::init();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string problem = cec::fuzz::feed(CEC_FUZZ_READER, data, size);
  if (!problem.empty()) {
    std::fprintf(stderr, "\nfuzz finding (%s): %s\n", CEC_FUZZ_READER, problem.c_str());
    std::fflush(stderr);
    std::abort();
  }
  return 0;
}
