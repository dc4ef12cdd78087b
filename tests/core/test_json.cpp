// JSON numbers (cec/core/json.h): every double written reads back as the same double, so a
// summary.json read by `cec report` prints the digits the evaluation printed; short values keep
// their short form.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "cec/core/json.h"

namespace {

std::string one_decimal(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

}  // namespace

TEST_CASE("json_number: short values keep their %g form", "[json]") {
  CHECK(cec::core::json_number(0.5) == "0.5");
  CHECK(cec::core::json_number(0.0001) == "0.0001");
  CHECK(cec::core::json_number(2.5) == "2.5");
  CHECK(cec::core::json_number(0.0175) == "0.0175");
  CHECK(cec::core::json_number(1e-05) == "1e-05");
  CHECK(cec::core::json_number(0.0) == "0");
  CHECK(cec::core::json_number(std::nan("")) == "null");
  CHECK(cec::core::json_number(std::numeric_limits<double>::infinity()) == "null");
}

TEST_CASE("json_number: every double reads back exactly", "[json]") {
  // The case seen: a mean of 0.0175 less one ulp, printed 1.7 by the runner and, written with six
  // digits ("0.0175"), read back as 0.0175 and printed 1.8 by cec report.
  const double mean = std::nextafter(0.0175, 0.0);
  const std::string text = cec::core::json_number(mean);
  CHECK(std::strtod(text.c_str(), nullptr) == mean);
  CHECK(one_decimal(100 * std::strtod(text.c_str(), nullptr)) == "1.7");
  CHECK(one_decimal(100 * std::strtod("0.0175", nullptr)) == "1.8");  // what six digits gave

  const double samples[] = {0.1 + 0.2, 1.0 / 3, 1234567.0, 123456789012345678.0, 1e-300, -2.0 / 7,
                            std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min()};
  for (double v : samples) {
    INFO(v << " written as " << cec::core::json_number(v));
    CHECK(std::strtod(cec::core::json_number(v).c_str(), nullptr) == v);
  }
  std::mt19937_64 rng(7);
  for (int i = 0; i < 10000; ++i) {
    const uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string s = cec::core::json_number(v);
    INFO("bits " << bits << " written as " << s);
    REQUIRE(std::strtod(s.c_str(), nullptr) == v);
  }
}

TEST_CASE("JsonLine writes doubles with json_number", "[json]") {
  const double mean = std::nextafter(0.0175, 0.0);
  cec::core::JsonLine line;
  line.add("mean", mean).add("half", 0.5);
  CHECK(line.str() == "{\"mean\": " + cec::core::json_number(mean) + ", \"half\": 0.5}");
  CHECK(cec::core::json_number(mean) != "0.0175");
}

TEST_CASE("JsonLine nests objects and arrays and extends an object it wrote", "[json]") {
  using cec::core::JsonLine;
  const JsonLine inner = JsonLine().add("a", 1).add("b", "x\"y");
  const JsonLine line = JsonLine().add("k", inner).add("list", std::vector<JsonLine>{inner, JsonLine()}).add(
      "empty", std::vector<JsonLine>{});
  // Hand-written: the one format (", " and ": " separators, keys in the order added).
  CHECK(line.str() == R"({"k": {"a": 1, "b": "x\"y"}, "list": [{"a": 1, "b": "x\"y"}, {}], "empty": []})");
  // An object read back from a file (with its newline) takes further keys in the same format.
  CHECK(JsonLine::extending(line.str() + "\n", "f.json").add("more", true).str() ==
        R"({"k": {"a": 1, "b": "x\"y"}, "list": [{"a": 1, "b": "x\"y"}, {}], "empty": [], "more": true})");
  CHECK(JsonLine::extending("  {}\n", "f.json").add("only", 2).str() == R"({"only": 2})");
  CHECK_THROWS_WITH(JsonLine::extending("[1, 2]", "f.json"), "f.json: expected a JSON object, found other text");
  CHECK_THROWS_WITH(JsonLine::extending("\n", "f.json"), "f.json: expected a JSON object, found an empty file");
}
