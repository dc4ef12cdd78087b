// The shared part of the TorchScript exports (cec/export/policy_export.cpp for CEC, the
// baselines' *_script.cpp emitters beside their models): a writer of TorchScript source that
// names the native weights it reads, one-line emitters of the common layers (Linear, LayerNorm,
// Conv2d, norms, the Mlp of models/mlp.h), the image encoders of models/ (IMPALA CNN, symbolic
// encoder, ResNet-18 + spatial softmax) as methods, input checks in the layout of cec::fail_input,
// and the module plumbing (weights copied in as attributes, the spec metadata).
#pragma once
#include <torch/script.h>
#include <torch/torch.h>

#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "models/impala_cnn.h"
#include "models/obs_spec.h"
#include "models/resnet_spatial_softmax.h"
#include "models/symbolic_encoder.h"

namespace cec::exporting::script {

// Where every exported module's input errors come from (the first part of their message).
inline constexpr const char* kWhere = "cec exported policy";
// TorchScript's integer codes of the dtypes (c10::ScalarType), used instead of torch.<dtype> names.
inline constexpr int kUInt8 = static_cast<int>(torch::kUInt8);
inline constexpr int kInt64 = static_cast<int>(torch::kInt64);
inline constexpr int kFloat32 = static_cast<int>(torch::kFloat32);
inline constexpr int kFloat64 = static_cast<int>(torch::kFloat64);
inline constexpr int kBool = static_cast<int>(torch::kBool);
inline std::string code(int dtype_code) { return std::to_string(dtype_code); }

// A Python string literal.
std::string py_str(const std::string& s);
// A float literal that keeps every digit ("1.0", "0.10000000000000001").
std::string num(double v);
// "[B, 3, 72, 96]": the spec text of the error messages, and the TorchScript list a shape is
// compared with (B is the batch variable there).
std::string lead_shape(const std::vector<int64_t>& shape);
// Attribute name of a native parameter/buffer path ("encoder_rgb.stack0_conv.weight" ->
// "encoder_rgb__stack0_conv__weight"): TorchScript attributes cannot hold dots.
std::string attr_name(const std::string& path);

// The source text under construction plus the set of weights it may refer to (the paths of the
// modules added, each under its prefix: add_weights(vae, "vae.") -> "vae.decoder.linear0.weight").
class Writer {
 public:
  Writer() = default;
  explicit Writer(const torch::nn::Module& module, const std::string& prefix = "") { add_weights(module, prefix); }
  void add_weights(const torch::nn::Module& module, const std::string& prefix = "");
  // "self.<attr>" for a native weight path; a path the modules do not have is a bug of the emitter.
  std::string w(const std::string& path) const;
  bool has(const std::string& path) const { return names_.count(path) > 0; }
  void line(int indent, const std::string& text) { out_ << std::string(4 * indent, ' ') << text << "\n"; }
  void blank() { out_ << "\n"; }
  std::string str() const { return out_.str(); }

 private:
  std::set<std::string> names_;
  std::ostringstream out_;
};

// Expressions of one layer applied to the expression x, the layer's weights at `path`.
std::string linear(const Writer& W, const std::string& x, const std::string& path);
std::string layer_norm(const Writer& W, const std::string& x, const std::string& path, int64_t d, double eps = 1e-5);
std::string conv(const Writer& W, const std::string& x, const std::string& path, int64_t stride, int64_t pad);
// models/resnet18's norm layer in eval mode: "batch" (running statistics) or "group" (16 groups).
std::string norm(const Writer& W, const std::string& x, const std::string& path, const std::string& kind,
                 int64_t channels);
// Lines `out = ...` of an Mlp (models/mlp.h) at `path` with `layers` Linear layers, ReLU between.
void mlp(Writer& W, int indent, const std::string& out, const std::string& in, const std::string& path, int64_t layers);
// The same for a stack of Linear layers at path + "linear<i>" (robomimic's ObsMlp layout); the
// input expression `in` is read once.
void linears(Writer& W, int indent, const std::string& out, const std::string& in, const std::string& path,
             size_t count);

// An image encoder of models/ as `def <name>(self, x: Tensor) -> Tensor`: obs [B, C, H, W]
// (uint8 or float) -> features [B, F], in eval mode (centre crop, BatchNorm running statistics).
// kind "impala" (models/impala_cnn), "symbolic" (models/symbolic_encoder) or anything else
// (models/resnet_spatial_softmax, from `camera`); the weights under `path`.
struct ImageEncoderSpec {
  std::string kind;
  models::ImpalaCnnOptions impala;
  models::SymbolicEncoderOptions symbolic;
  models::ResNetSpatialSoftmaxOptions camera;
};
void image_encoder_method(Writer& W, const std::string& name, const std::string& path, const models::ObsKeySpec& key,
                          const ImageEncoderSpec& encoder);

// `def _dtype_name(self, x: Tensor) -> str` for the error messages.
void dtype_name_method(Writer& W);
// A failing assert (TorchScript's C++ compiler has no exception classes; an assert raises
// "AssertionError: <message>") with the message layout of cec::fail_input:
// "<kWhere>: <key>: expected <expected>[ with B = <B>], found <found_expr>".
std::string fail(const std::string& key, const std::string& expected, const std::string& found_expr,
                 bool with_batch = false);
// Lines checking that `dict` (a Dict[str, Tensor] variable, e.g. "obs") holds every key of the
// spec as [B, ...shape] in the key's dtype (B a variable of the emitted code).
void check_obs(Writer& W, int indent, const std::vector<models::ObsKeySpec>& spec, const std::string& dict = "obs");
// Lines checking that variable `name` is a [B] tensor of dtype code `dtype` (described as `spec`);
// with define_batch, B is taken from it first (it must then be 1-D).
void check_vector(Writer& W, int indent, const std::string& name, int dtype, const std::string& spec,
                  bool define_batch = false);
// Lines checking state[key]: its presence, then shape `want` (a TorchScript list expression;
// empty: a scalar) and dtype.
void check_state_key(Writer& W, int indent, const std::string& key, const std::string& want, int dtype,
                     const std::string& spec);

// Copies the parameters and buffers of `module` into `m` as attributes named attr_name(prefix +
// path) (detached, cloned, contiguous); `used` catches two weights mapping to one name.
void copy_weights(torch::jit::Module& m, const torch::nn::Module& module, const std::string& prefix,
                  std::set<std::string>& used);
// The attributes every exported module has: cec_format_version, framework_version, preset,
// source, obs_keys, obs_shapes, obs_dtypes, action_discrete, n_actions, action_dim,
// observation_spec_json, action_spec_json.
void register_common_attributes(torch::jit::Module& m, int64_t format_version, const std::string& preset,
                                const std::string& source, const std::vector<models::ObsKeySpec>& spec,
                                const models::ActionSpec& action);

}  // namespace cec::exporting::script
