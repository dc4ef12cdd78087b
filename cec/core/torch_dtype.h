// The one conversion between core::DType (cec/core/array_spec.h) and torch's dtypes, and the
// dtype/shape text of tensors that input errors print as "found".
#pragma once
#include <torch/torch.h>

#include <optional>
#include <string>

#include "cec/core/array_spec.h"

namespace cec::core {

torch::ScalarType to_torch(DType d);
// nullopt for torch dtypes without a DType (complex, bfloat16, ...).
std::optional<DType> from_torch(torch::ScalarType t);
// The DType of a tensor's elements; an Error naming `what` when it has none.
DType dtype_of(const torch::Tensor& t, const std::string& what);

// "uint8", "float32", ... (numpy's names; torch's own for dtypes without a DType).
std::string dtype_name(torch::ScalarType t);
bool is_float(torch::ScalarType t);  // float16, float32 or float64
// "float32 [T,9]" of a tensor, "nothing" when undefined (the "found" part of input errors).
std::string tensor_desc(const torch::Tensor& t);
// A zero tensor [leading..., spec.shape...] of the spec's dtype.
torch::Tensor zeros_like_spec(const std::vector<int64_t>& leading, const ArraySpec& spec);

}  // namespace cec::core
