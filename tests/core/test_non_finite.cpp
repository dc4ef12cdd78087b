// first_non_finite on hand-made tensors: the first bad step in step order, the element within it,
// NaN told from inf by the whole step, nothing for finite, integer and empty tensors.
#include <catch2/catch.hpp>

#include <limits>

#include "cec/core/non_finite.h"

using cec::core::first_non_finite;

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
}  // namespace

TEST_CASE("first_non_finite names the first bad step and its element", "[core][finite]") {
  // [T=3, 2, 2]: step 0 finite; step 1 has inf at (1, 0), flat element 2; step 2 has a NaN.
  auto t = torch::zeros({3, 2, 2});
  t[1][1][0] = kInf;
  t[2][0][1] = kNan;
  const auto r = first_non_finite(t);
  REQUIRE(r);
  CHECK(r.step == 1);
  CHECK(r.element == 2);
  CHECK_FALSE(r.nan);

  // A NaN later in the same step makes the step a NaN step; the element is still the first bad one.
  t[1][1][1] = kNan;
  const auto r2 = first_non_finite(t);
  CHECK(r2.step == 1);
  CHECK(r2.element == 2);
  CHECK(r2.nan);

  // -inf, float64 and 1-D tensors (one value per step).
  auto d = torch::tensor({0.5, 1.0, -std::numeric_limits<double>::infinity(), 2.0}, torch::kFloat64);
  const auto r3 = first_non_finite(d);
  CHECK(r3.step == 2);
  CHECK(r3.element == 0);
  CHECK_FALSE(r3.nan);

  // float16 is searched as well.
  auto h = torch::ones({2, 3}, torch::kFloat16);
  h[1][2] = kNan;
  const auto r4 = first_non_finite(h);
  CHECK(r4.step == 1);
  CHECK(r4.element == 2);
  CHECK(r4.nan);
}

TEST_CASE("first_non_finite finds nothing in finite, integer, empty or undefined tensors", "[core][finite]") {
  CHECK_FALSE(first_non_finite(torch::full({4, 3}, 1e30f)));
  CHECK(first_non_finite(torch::arange(6, torch::kInt64).view({3, 2})).step == -1);
  CHECK_FALSE(first_non_finite(torch::zeros({0, 5})));
  CHECK_FALSE(first_non_finite(torch::Tensor()));
  CHECK_FALSE(first_non_finite(torch::ones({5}, torch::kBool)));
}
