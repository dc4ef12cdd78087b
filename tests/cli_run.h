// Runs the built `cec` binary as a user would (from the source folder, CEC_THREADS=1) and returns
// its exit code and combined stdout + stderr; shared by the tests of the commands.
#pragma once
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "cec/core/fs.h"
#include "test_paths.h"

namespace cec::test {

struct Run {
  int code = -1;
  std::string output;
};

// A shell script run from the source folder: exit code and combined stdout + stderr.
inline Run shell(const std::string& script) {
  Run r;
  FILE* p = ::popen(("cd " + std::string(CEC_SOURCE_DIR) + " && (" + script + ") 2>&1").c_str(), "r");
  REQUIRE(p);
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// A built binary of the project run from the source folder with CEC_THREADS=1.
inline Run run_binary(const std::string& exe, const std::string& args) {
  REQUIRE(cec::core::file_exists(exe));  // built by scripts/test.sh
  return shell("CEC_THREADS=1 " + exe + " " + args);
}

inline Run cec_cli(const std::string& args) { return run_binary(std::string(CEC_BINARY_DIR) + "/cec", args); }

}  // namespace cec::test
