// The packaging side of the TorchScript exports (cec/export/policy_export.cpp for CEC, the
// baselines' *_script.cpp emitters beside their models): input checks in the layout of
// cec::fail_input and the module plumbing (the spec metadata). The source writer, the layer
// expressions and the weight copy live in models/script_writer.h, each model module's TorchScript
// twin beside its forward() (models/*: `*_script`); their names are re-exported here so that the
// emitters outside models/ write `script::Writer`, `script::linear`, `script::mlp` as before.
#pragma once
#include <torch/script.h>
#include <torch/torch.h>

#include <string>
#include <vector>

#include "models/image_encoder_script.h"
#include "models/mlp.h"
#include "models/obs_spec.h"
#include "models/resnet18.h"
#include "models/script_writer.h"

namespace cec::exporting::script {

using models::script::attr_name;
using models::script::code;
using models::script::conv;
using models::script::copy_weights;
using models::script::kBool;
using models::script::kFloat32;
using models::script::kFloat64;
using models::script::kInt64;
using models::script::kUInt8;
using models::script::layer_norm;
using models::script::linear;
using models::script::num;
using models::script::py_str;
using models::script::Writer;
using models::ImageEncoderSpec;

// Where every exported module's input errors come from (the first part of their message).
inline constexpr const char* kWhere = "cec exported policy";

// "[B, 3, 72, 96]": the spec text of the error messages, and the TorchScript list a shape is
// compared with (B is the batch variable there).
std::string lead_shape(const std::vector<int64_t>& shape);

// models/resnet18's norm layer in eval mode: "batch" (running statistics) or "group" (16 channels
// per group).
inline std::string norm(const Writer& W, const std::string& x, const std::string& path, const std::string& kind,
                        int64_t channels) {
  return models::resnet18_norm_script(W, x, path, kind, channels);
}
// Lines `out = ...` of an Mlp (models/mlp.h) at `path` with `layers` Linear layers, ReLU between.
inline void mlp(Writer& W, int indent, const std::string& out, const std::string& in, const std::string& path,
                int64_t layers) {
  models::mlp_script(W, indent, out, in, path, layers);
}
// The same for a stack of Linear layers at path + "linear<i>" (robomimic's ObsMlp layout); the
// input expression `in` is read once.
void linears(Writer& W, int indent, const std::string& out, const std::string& in, const std::string& path,
             size_t count);
// An image encoder of models/ as `def <name>(self, x: Tensor) -> Tensor` (models/image_encoder_script.h).
inline void image_encoder_method(Writer& W, const std::string& name, const std::string& path,
                                 const core::ObsSpec& key, const ImageEncoderSpec& encoder) {
  models::image_encoder_script(W, name, path, key, encoder);
}

// `def _dtype_name(self, x: Tensor) -> str` for the error messages.
void dtype_name_method(Writer& W);
// A failing assert (TorchScript's C++ compiler has no exception classes; an assert raises
// "AssertionError: <message>") with the message layout of cec::fail_input:
// "<kWhere>: <key>: expected <expected>[ with B = <B>], found <found_expr>".
std::string fail(const std::string& key, const std::string& expected, const std::string& found_expr,
                 bool with_batch = false);
// Lines checking that `dict` (a Dict[str, Tensor] variable, e.g. "obs") holds every key of the
// spec as [B, ...shape] in the key's dtype (B a variable of the emitted code).
void check_obs(Writer& W, int indent, const std::vector<core::ObsSpec>& spec, const std::string& dict = "obs");
// Lines checking that variable `name` is a [B] tensor of dtype code `dtype` (described as `spec`);
// with define_batch, B is taken from it first (it must then be 1-D).
void check_vector(Writer& W, int indent, const std::string& name, int dtype, const std::string& spec,
                  bool define_batch = false);
// Lines checking state[key]: its presence, then shape `want` (a TorchScript list expression;
// empty: a scalar) and dtype.
void check_state_key(Writer& W, int indent, const std::string& key, const std::string& want, int dtype,
                     const std::string& spec);

// The attributes every exported module has: cec_format_version, framework_version, preset,
// source, obs_keys, obs_shapes, obs_dtypes, action_discrete, n_actions, action_dim,
// observation_spec_json, action_spec_json.
void register_common_attributes(torch::jit::Module& m, int64_t format_version, const std::string& preset,
                                const std::string& source, const std::vector<core::ObsSpec>& spec,
                                const models::ActionSpec& action);

}  // namespace cec::exporting::script
