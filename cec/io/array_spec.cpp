// Per-step array types and their names.
#include "cec/io/array_spec.h"

namespace cec::io {

int64_t ArraySpec::numel() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::string ArraySpec::str() const { return dtype_name(dtype) + " " + shape_str(shape); }

std::string dtype_name(torch::ScalarType dtype) {
  switch (dtype) {
    case torch::kUInt8: return "uint8";
    case torch::kInt8: return "int8";
    case torch::kInt16: return "int16";
    case torch::kInt32: return "int32";
    case torch::kInt64: return "int64";
    case torch::kFloat16: return "float16";
    case torch::kFloat32: return "float32";
    case torch::kFloat64: return "float64";
    case torch::kBool: return "bool";
    default: return c10::toString(dtype);
  }
}

std::string shape_str(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? "," : "") + std::to_string(shape[i]);
  return s + "]";
}

bool is_float(torch::ScalarType dtype) {
  return dtype == torch::kFloat32 || dtype == torch::kFloat64 || dtype == torch::kFloat16;
}

std::string tensor_desc(const torch::Tensor& t) {
  if (!t.defined()) return "nothing";
  return dtype_name(t.scalar_type()) + " " + shape_str(t.sizes().vec());
}

}  // namespace cec::io
