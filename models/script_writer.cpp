// TorchScript source writer and the layer expressions shared by the modules' emitters.
#include "models/script_writer.h"

#include <torch/script.h>

#include <cctype>
#include <cstdio>

#include "cec/core/error.h"

namespace cec::models::script {

std::string py_str(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string attr_name(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == '.') out += "__";
    else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') out += c;
    else out += '_';
  }
  return out;
}

void Writer::add_weights(const torch::nn::Module& module, const std::string& prefix) {
  for (const auto& p : module.named_parameters()) names_.insert(prefix + p.key());
  for (const auto& b : module.named_buffers()) names_.insert(prefix + b.key());
}

std::string Writer::w(const std::string& path) const {
  check(names_.count(path) > 0, "TorchScript export: the module has no weight '" + path + "'");
  return "self." + attr_name(path);
}

std::string linear(const Writer& W, const std::string& x, const std::string& path) {
  const std::string bias = W.has(path + ".bias") ? W.w(path + ".bias") : "None";
  return "torch.linear(" + x + ", " + W.w(path + ".weight") + ", " + bias + ")";
}

std::string layer_norm(const Writer& W, const std::string& x, const std::string& path, int64_t d, double eps) {
  return "torch.layer_norm(" + x + ", [" + std::to_string(d) + "], " + W.w(path + ".weight") + ", " +
         W.w(path + ".bias") + ", " + num(eps) + ", False)";
}

std::string conv(const Writer& W, const std::string& x, const std::string& path, int64_t stride, int64_t pad) {
  const std::string bias = W.has(path + ".bias") ? W.w(path + ".bias") : "None";
  const std::string s = std::to_string(stride), p = std::to_string(pad);
  return "torch.conv2d(" + x + ", " + W.w(path + ".weight") + ", " + bias + ", [" + s + ", " + s + "], [" + p + ", " +
         p + "], [1, 1], 1)";
}

void copy_weights(torch::jit::Module& m, const torch::nn::Module& module, const std::string& prefix,
                  std::set<std::string>& used) {
  auto add = [&](const std::string& path, const torch::Tensor& t, bool buffer) {
    const std::string name = attr_name(prefix + path);
    check(used.insert(name).second, "TorchScript export: two weights map to the attribute '" + name + "'");
    const torch::Tensor copy = t.detach().clone().contiguous();
    if (buffer) m.register_buffer(name, copy);
    else m.register_parameter(name, copy, false);
  };
  for (const auto& p : module.named_parameters()) add(p.key(), p.value(), false);
  for (const auto& b : module.named_buffers()) add(b.key(), b.value(), true);
}

}  // namespace cec::models::script
