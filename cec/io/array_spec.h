// The type of one stored array as seen per step: element dtype and the shape without the leading
// time axis. Shared by the episode store and the RoboMimic reader to describe observation keys.
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

namespace cec::io {

struct ArraySpec {
  torch::ScalarType dtype = torch::kFloat32;
  std::vector<int64_t> shape;  // per-step shape, e.g. {3, 72, 96} or {9}; {} for scalars

  int64_t numel() const;  // elements per step
  // "uint8 [72,96,3]"
  std::string str() const;
  bool operator==(const ArraySpec& o) const { return dtype == o.dtype && shape == o.shape; }
  bool operator!=(const ArraySpec& o) const { return !(*this == o); }
};

// "uint8", "float32", ... (the names numpy and h5py use).
std::string dtype_name(torch::ScalarType dtype);
// "[T,72,96,3]"-style text for a full tensor shape.
std::string shape_str(const std::vector<int64_t>& shape);
// float16, float32 or float64.
bool is_float(torch::ScalarType dtype);
// "float32 [T,9]" of a tensor, "nothing" when undefined (the "found" part of input errors).
std::string tensor_desc(const torch::Tensor& t);

}  // namespace cec::io
