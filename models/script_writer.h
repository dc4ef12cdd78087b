// The writer of TorchScript source that every module's emitter (its `*_script` function, beside
// its forward()) writes into: the source text, the native weight paths it may read, and the
// one-line expressions of the torch::nn layers (Linear, LayerNorm, Conv2d). cec/export packages
// the source into a module; copy_weights stores the weights under the names Writer::w uses.
#pragma once
#include <torch/torch.h>

#include <set>
#include <sstream>
#include <string>

namespace torch::jit {
struct Module;
}  // namespace torch::jit

namespace cec::models::script {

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

// Copies the parameters and buffers of `module` into `m` as attributes named attr_name(prefix +
// path) (detached, cloned, contiguous); `used` catches two weights mapping to one name.
void copy_weights(torch::jit::Module& m, const torch::nn::Module& module, const std::string& prefix,
                  std::set<std::string>& used);

}  // namespace cec::models::script
