// The one array description (cec/core/array_spec.h) and its one conversion to torch
// (cec/core/torch_dtype.h), checked against torch's own element sizes, names and float test.
#include <catch2/catch.hpp>

#include "cec/core/torch_dtype.h"

using cec::core::DType;

TEST_CASE("every DType converts to torch and back, with torch's element size and float test") {
  REQUIRE(cec::core::all_dtypes().size() == 9);
  for (DType d : cec::core::all_dtypes()) {
    const torch::ScalarType t = cec::core::to_torch(d);
    INFO(cec::core::dtype_name(d));
    CHECK(cec::core::from_torch(t) == d);
    CHECK(cec::core::dtype_size(d) == c10::elementSize(t));
    CHECK(cec::core::is_float(d) == c10::isFloatingType(t));
    CHECK(cec::core::dtype_name(t) == cec::core::dtype_name(d));
    CHECK(cec::core::enum_from_name<DType>(cec::core::dtype_name(d)) == d);
    CHECK(cec::core::zeros_like_spec({2}, {d, {3}}).scalar_type() == t);
  }
  // numpy's names (what h5py writes and the configs say).
  CHECK(std::string(cec::core::dtype_name(DType::kUInt8)) == "uint8");
  CHECK(std::string(cec::core::dtype_name(DType::kFloat16)) == "float16");
  CHECK(cec::core::dtype_name(torch::kInt64) == "int64");
  // A torch dtype without a DType keeps torch's name and is no DType.
  CHECK_FALSE(cec::core::from_torch(torch::kComplexFloat).has_value());
  CHECK(cec::core::dtype_name(torch::kBFloat16) == "BFloat16");
  REQUIRE_THROWS_WITH(cec::core::dtype_of(torch::zeros({1}, torch::kComplexFloat), "obs['x']"),
                      Catch::Contains("obs['x']") && Catch::Contains("ComplexFloat"));
}

TEST_CASE("array and observation specs: elements, bytes, text, image or low-dim") {
  const cec::core::ArraySpec a{DType::kUInt8, {72, 96, 3}};
  CHECK(a.numel() == 72 * 96 * 3);
  CHECK(a.bytes() == 72u * 96u * 3u);
  CHECK(a.str() == "uint8 [72,96,3]");
  CHECK(cec::core::ArraySpec{DType::kFloat64, {}}.str() == "float64 []");
  CHECK(cec::core::ArraySpec{DType::kFloat64, {}}.numel() == 1);
  const cec::core::ObsSpec rgb{"rgb", {3, 72, 96}, DType::kUInt8};
  const cec::core::ObsSpec pos{"pos", {9}, DType::kFloat32};
  CHECK(rgb.is_image());
  CHECK_FALSE(rgb.is_low_dim());
  CHECK(pos.is_low_dim());
  CHECK(pos.bytes() == 36u);
  CHECK(rgb.array() == cec::core::ArraySpec{DType::kUInt8, {3, 72, 96}});
  CHECK(cec::core::tensor_desc(torch::zeros({5, 9})) == "float32 [5,9]");
  CHECK(cec::core::tensor_desc(torch::Tensor()) == "nothing");
}
