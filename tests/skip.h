// Skipped checks that show as skipped (docs/building.md): CEC_SKIP(kind, message) prints
// "CEC-SKIPPED (<kind>): <message>" on stdout, which every discovered test's
// SKIP_REGULAR_EXPRESSION turns into CTest's "Skipped" status, appends "<kind>\t<test>\t<message>"
// to the file $CEC_SKIP_LOG names (scripts/test.sh lists them and fails on a "setup" skip), and
// returns from the test case. Kinds: "setup", a cross-check whose tool scripts/setup.sh installs
// (Debian's python3-torch, python3-h5py, python3-protobuf; the cec binary); "machine", what this
// CPU or LibTorch build lacks, or what the user's environment overrides on purpose.
#pragma once
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

namespace cec::test {

inline void report_skip(const char* kind, const std::string& message) {
  const std::string test = Catch::getResultCapture().getCurrentTestName();
  std::cout << "CEC-SKIPPED (" << kind << "): " << message << std::endl;
  WARN("skipped (" << kind << "): " << message);
  if (const char* log = std::getenv("CEC_SKIP_LOG")) {
    if (std::FILE* f = std::fopen(log, "a")) {
      std::fprintf(f, "%s\t%s\t%s\n", kind, test.c_str(), message.c_str());
      std::fclose(f);
    }
  }
}

}  // namespace cec::test

#define CEC_SKIP(kind, message)                        \
  do {                                                 \
    std::ostringstream cec_skip_os_;                   \
    cec_skip_os_ << message;                           \
    ::cec::test::report_skip(kind, cec_skip_os_.str()); \
    return;                                            \
  } while (0)
