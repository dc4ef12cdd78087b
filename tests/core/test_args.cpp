// Command-line arguments: flags with values, switches, overrides, positionals, repeated flags.
#include <catch2/catch.hpp>

#include "cec/core/args.h"
#include "cec/core/error.h"

using cec::core::Args;

TEST_CASE("args: flags, switches, overrides, positionals, and a flag given twice") {
  const Args a({"run", "--out", "dir", "--resume", "x.y=3", "--rename", "A (b)=C", "--rename=D=E", "more"}, {"--resume"});
  CHECK(a.positionals() == std::vector<std::string>{"run", "more"});
  CHECK(a.overrides() == std::vector<std::string>{"x.y=3"});
  CHECK(a.get("--out") == "dir");
  CHECK(a.has("--resume"));
  CHECK(a.get("--resume").empty());
  // get() is the last value; get_all() every value in order (values may hold '=').
  CHECK(a.get("--rename") == "D=E");
  CHECK(a.get_all("--rename") == std::vector<std::string>{"A (b)=C", "D=E"});
  CHECK(a.get_all("--absent").empty());
  CHECK_THROWS_WITH(a.allow_only({"--out"}), Catch::Contains("--resume") || Catch::Contains("--rename"));
}
