// Skipped checks (tests/skip.h): the marker CTest's SKIP_REGULAR_EXPRESSION turns into "Skipped",
// the log line scripts/test.sh lists, and the return from the test case.
#include <catch2/catch.hpp>

#include <filesystem>

#include "cli_run.h"
#include "scratch.h"
#include "skip.h"
#include "test_paths.h"
#include "cec/core/fs.h"

// Run only by the test below (hidden: not discovered by CTest).
TEST_CASE("skip marker demo", "[.skipdemo]") {
  CEC_SKIP("machine", "demo skip, " << 2 << " words");
  FAIL("CEC_SKIP returned from the test case");
}

TEST_CASE("a skipped check prints CTest's skip marker, is logged and ends the test case", "[skip]") {
  const std::string log = cec::test::fresh_path("core", "skip/skipped.log");
  std::filesystem::create_directories(std::filesystem::path(log).parent_path());
  const auto r = cec::test::shell("CEC_SKIP_LOG=" + log + " " + std::string(CEC_BINARY_DIR) +
                                  "/tests/test_core '[.skipdemo]'");
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("CEC-SKIPPED (machine): demo skip, 2 words"));
  CHECK(cec::core::read_text(log) == "machine\tskip marker demo\tdemo skip, 2 words\n");
  // The property every discovered test carries, in the CMake function that registers them.
  CHECK_THAT(cec::core::read_text(std::string(CEC_SOURCE_DIR) + "/cmake/CecTargets.cmake"),
             Catch::Contains("SKIP_REGULAR_EXPRESSION \"CEC-SKIPPED\""));
}
