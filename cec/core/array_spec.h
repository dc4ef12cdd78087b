// The one description of an array per step, shared by every layer (torch-free, so the envs and the
// exported-policy runner use it too): element type, per-step shape, and for observations the key.
// The environments declare their observations with it, the policy and the baselines read the same
// type from their configs, and the episode store and the RoboMimic reader describe stored keys
// with it. Conversions to and from torch's dtypes are in cec/core/torch_dtype.h.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cec/core/enum_names.h"

namespace cec::core {

// Element types, named as numpy and h5py name them ("uint8", "float32", ...).
enum class DType { kBool, kUInt8, kInt8, kInt16, kInt32, kInt64, kFloat16, kFloat32, kFloat64 };

const char* dtype_name(DType d);  // enum_name(d)
size_t dtype_size(DType d);  // bytes per element
bool is_float(DType d);      // float16, float32 or float64
// Every DType, in declaration order (the allowed values of a config key).
const std::vector<DType>& all_dtypes();

template <>
struct EnumNames<DType> {
  static std::vector<std::pair<DType, const char*>> values();
};

// "[T,72,96,3]"-style text for a shape.
std::string shape_str(const std::vector<int64_t>& shape);

// One array per step: dtype and the shape without the leading time axis ({} for scalars).
struct ArraySpec {
  DType dtype = DType::kFloat32;
  std::vector<int64_t> shape;  // e.g. {3, 72, 96} or {9}

  int64_t numel() const;  // elements per step
  size_t bytes() const { return static_cast<size_t>(numel()) * dtype_size(dtype); }
  std::string str() const;  // "uint8 [72,96,3]"
  bool operator==(const ArraySpec& o) const { return dtype == o.dtype && shape == o.shape; }
  bool operator!=(const ArraySpec& o) const { return !(*this == o); }
};

// One named observation key, e.g. {"rgb", {3, 72, 96}, kUInt8}: what an env emits and a policy
// reads (images CHW). 3-D keys are images for an image encoder, 1-D keys low-dim vectors.
struct ObsSpec {
  std::string key;
  std::vector<int64_t> shape;
  DType dtype = DType::kUInt8;

  ArraySpec array() const { return {dtype, shape}; }
  int64_t numel() const { return array().numel(); }
  size_t bytes() const { return array().bytes(); }
  bool is_image() const { return shape.size() == 3; }
  bool is_low_dim() const { return shape.size() == 1; }
  bool operator==(const ObsSpec& o) const { return key == o.key && shape == o.shape && dtype == o.dtype; }

  template <class V>
  void fields(V& v) {
    v("key", key);
    v("shape", shape);
    v("dtype", dtype);
  }
};

}  // namespace cec::core
