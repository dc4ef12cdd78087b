// The CSV number format (cec/core/csv.h): 9 significant digits, so that every float32 value reads
// back exactly; NaN as an empty cell.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>

#include "cec/core/csv.h"

TEST_CASE("csv numbers: any float32 reads back exactly, short values stay short, NaN is empty") {
  using cec::core::csv_number;
  CHECK(csv_number(0.5) == "0.5");
  CHECK(csv_number(2000) == "2000");
  CHECK(csv_number(-13.29) == "-13.29");
  CHECK(csv_number(1e-5) == "1e-05");
  CHECK(csv_number(std::numeric_limits<double>::quiet_NaN()).empty());
  CHECK(csv_number(std::numeric_limits<double>::infinity()) == "inf");
  std::mt19937 gen(7);
  std::uniform_int_distribution<uint32_t> bits;
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const uint32_t b = bits(gen);
    float f;
    std::memcpy(&f, &b, sizeof f);
    if (!std::isfinite(f)) continue;
    const std::string s = csv_number(f);
    CHECK(static_cast<float>(std::strtod(s.c_str(), nullptr)) == f);
    ++checked;
  }
  CHECK(checked > 19000);
}
