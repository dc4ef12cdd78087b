// Element types, their names and sizes; per-step array specs.
#include "cec/core/array_spec.h"

namespace cec::core {

std::vector<std::pair<DType, const char*>> EnumNames<DType>::values() {
  return {{DType::kBool, "bool"},       {DType::kUInt8, "uint8"},     {DType::kInt8, "int8"},
          {DType::kInt16, "int16"},     {DType::kInt32, "int32"},     {DType::kInt64, "int64"},
          {DType::kFloat16, "float16"}, {DType::kFloat32, "float32"}, {DType::kFloat64, "float64"}};
}

const char* dtype_name(DType d) { return enum_name(d); }

size_t dtype_size(DType d) {
  switch (d) {
    case DType::kBool:
    case DType::kUInt8:
    case DType::kInt8: return 1;
    case DType::kInt16:
    case DType::kFloat16: return 2;
    case DType::kInt32:
    case DType::kFloat32: return 4;
    case DType::kInt64:
    case DType::kFloat64: return 8;
  }
  return 0;
}

bool is_float(DType d) { return d == DType::kFloat16 || d == DType::kFloat32 || d == DType::kFloat64; }

const std::vector<DType>& all_dtypes() {
  static const std::vector<DType> all = [] {
    std::vector<DType> v;
    for (const auto& [d, name] : EnumNames<DType>::values()) v.push_back(d);
    return v;
  }();
  return all;
}

std::string shape_str(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? "," : "") + std::to_string(shape[i]);
  return s + "]";
}

int64_t ArraySpec::numel() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::string ArraySpec::str() const { return std::string(dtype_name(dtype)) + " " + shape_str(shape); }

}  // namespace cec::core
