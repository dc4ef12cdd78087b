// DType <-> torch::ScalarType, in one table.
#include "cec/core/torch_dtype.h"

#include "cec/core/error.h"

namespace cec::core {
namespace {

const std::vector<std::pair<DType, torch::ScalarType>>& table() {
  static const std::vector<std::pair<DType, torch::ScalarType>> t = {
      {DType::kBool, torch::kBool},       {DType::kUInt8, torch::kUInt8},     {DType::kInt8, torch::kInt8},
      {DType::kInt16, torch::kInt16},     {DType::kInt32, torch::kInt32},     {DType::kInt64, torch::kInt64},
      {DType::kFloat16, torch::kFloat16}, {DType::kFloat32, torch::kFloat32}, {DType::kFloat64, torch::kFloat64}};
  return t;
}

}  // namespace

torch::ScalarType to_torch(DType d) {
  for (const auto& [c, t] : table())
    if (c == d) return t;
  throw Error(std::string("to_torch: no torch dtype for ") + dtype_name(d));
}

std::optional<DType> from_torch(torch::ScalarType t) {
  for (const auto& [c, s] : table())
    if (s == t) return c;
  return std::nullopt;
}

DType dtype_of(const torch::Tensor& t, const std::string& what) {
  const auto d = from_torch(t.scalar_type());
  if (!d) throw Error(what + ": unsupported tensor dtype " + std::string(c10::toString(t.scalar_type())));
  return *d;
}

std::string dtype_name(torch::ScalarType t) {
  const auto d = from_torch(t);
  return d ? dtype_name(*d) : std::string(c10::toString(t));
}

bool is_float(torch::ScalarType t) {
  const auto d = from_torch(t);
  return d && is_float(*d);
}

std::string tensor_desc(const torch::Tensor& t) {
  if (!t.defined()) return "nothing";
  return dtype_name(t.scalar_type()) + " " + shape_str(t.sizes().vec());
}

torch::Tensor zeros_like_spec(const std::vector<int64_t>& leading, const ArraySpec& spec) {
  std::vector<int64_t> shape = leading;
  shape.insert(shape.end(), spec.shape.begin(), spec.shape.end());
  return torch::zeros(shape, to_torch(spec.dtype));
}

}  // namespace cec::core
