// Seeded RNG: reproducible streams, exact state round trip, unbiased integer draws.
#include <catch2/catch.hpp>

#include "cec/core/rng.h"

using cec::core::Rng;

TEST_CASE("same seed gives the same stream, state round-trips mid-stream") {
  Rng a(42), b(42);
  for (int i = 0; i < 10; ++i) REQUIRE(a.next_u64() == b.next_u64());
  const std::string s = a.state();
  const uint64_t x = a.next_u64();
  Rng c(7);
  c.set_state(s);
  REQUIRE(c.next_u64() == x);
}

TEST_CASE("uniform_int covers the range without bias (chi-square, 5 bins)") {
  Rng r(1);
  const int n = 50000, k = 5;
  std::vector<int> counts(k, 0);
  for (int i = 0; i < n; ++i) {
    const auto v = r.uniform_int(3, 7);
    REQUIRE(v >= 3);
    REQUIRE(v <= 7);
    counts[v - 3]++;
  }
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / double(k)) * (c - n / double(k)) / (n / double(k));
  REQUIRE(chi2 < 18.47);  // p = 0.001 critical value, 4 degrees of freedom
}

TEST_CASE("mix_seed gives distinct child seeds") {
  REQUIRE(cec::core::mix_seed(1, 0) != cec::core::mix_seed(1, 1));
  REQUIRE(cec::core::mix_seed(1, 0) != cec::core::mix_seed(2, 0));
}
