// The version string has one source, CMakeLists.txt's project() VERSION: core::version() and
// `cec version` print it.
#include <catch2/catch.hpp>

#include <regex>

#include "cec/core/fs.h"
#include "cec/core/version.h"
#include "cli_run.h"

TEST_CASE("core::version() and `cec version` are CMakeLists.txt's project() VERSION", "[cli]") {
  const std::string cmake = cec::core::read_text(std::string(CEC_SOURCE_DIR) + "/CMakeLists.txt");
  std::smatch m;
  REQUIRE(std::regex_search(cmake, m, std::regex(R"(project\(cec[^)]*VERSION ([0-9]+\.[0-9]+\.[0-9]+)\))")));
  CHECK(std::string(cec::core::version()) == m[1].str());
  const auto r = cec::test::cec_cli("version");
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::StartsWith("cec " + m[1].str() + " (LibTorch"));
}
