// Shared emitters of the TorchScript exports (script_writer.h): moved out of policy_export.cpp so
// that the baselines' emitters (cec/baselines/**/_script.cpp) write the same layers the same way.
#include "cec/export/script_writer.h"

#include <cctype>
#include <cstdio>

#include "cec/core/error.h"
#include "cec/core/version.h"
#include "cec/export/options_json.h"

namespace cec::exporting::script {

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

std::string lead_shape(const std::vector<int64_t>& shape) {
  std::string s = "[B";
  for (auto d : shape) s += ", " + std::to_string(d);
  return s + "]";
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

std::string norm(const Writer& W, const std::string& x, const std::string& path, const std::string& kind,
                 int64_t channels) {
  if (kind == "batch")
    return "torch.batch_norm(" + x + ", " + W.w(path + ".weight") + ", " + W.w(path + ".bias") + ", " +
           W.w(path + ".running_mean") + ", " + W.w(path + ".running_var") + ", False, 0.1, 1e-05, False)";
  return "torch.group_norm(" + x + ", " + std::to_string(channels / 16) + ", " + W.w(path + ".weight") + ", " +
         W.w(path + ".bias") + ", 1e-05, False)";
}

void mlp(Writer& W, int ind, const std::string& out, const std::string& in, const std::string& path, int64_t layers) {
  std::string x = in;
  for (int64_t i = 0; i < layers; ++i) {
    const std::string lin = linear(W, x, path + ".linear" + std::to_string(i));
    W.line(ind, out + " = " + (i + 1 < layers ? "torch.relu(" + lin + ")" : lin));
    x = out;
  }
}

void linears(Writer& W, int ind, const std::string& out, const std::string& in, const std::string& path, size_t count) {
  mlp(W, ind, out, in, path, static_cast<int64_t>(count));
}

void image_encoder_method(Writer& W, const std::string& name, const std::string& p, const models::ObsKeySpec& k,
                          const ImageEncoderSpec& e) {
  W.line(0, "def " + name + "(self, x: Tensor) -> Tensor:");
  W.line(1, "# obs[" + py_str(k.key) + "] [B, " + std::to_string(k.shape[0]) + ", " + std::to_string(k.shape[1]) +
                ", " + std::to_string(k.shape[2]) + "] -> features [B, F] (models/" +
                (e.kind == "impala" ? "impala_cnn" : e.kind == "symbolic" ? "symbolic_encoder" : "resnet_spatial_softmax") +
                ")");
  const bool u8 = k.dtype == "uint8";
  const std::string to_unit = u8 ? "h = x.to(" + code(kFloat32) + ") / 255.0" : "h = x.to(" + code(kFloat32) + ")";
  if (e.kind == "impala") {
    W.line(1, to_unit);
    for (size_t s = 0; s < e.impala.channels().size(); ++s) {
      const std::string sp = p + ".stack" + std::to_string(s);
      W.line(1, "h = torch.relu(" + conv(W, "h", sp + "_conv", 1, 1) + ")");
      W.line(1, "h = torch.max_pool2d(h, [3, 3], [2, 2], [1, 1], [1, 1], False)");
      for (int64_t b = 0; b < e.impala.blocks(); ++b) {
        const std::string bp = sp + "_block" + std::to_string(b);
        W.line(1, "h = h + torch.relu(" + conv(W, "torch.relu(" + conv(W, "h", bp + "_conv0", 1, 1) + ")", bp + "_conv1", 1, 1) + ")");
      }
    }
    W.line(1, "return torch.relu(" + linear(W, "torch.flatten(h, 1)", p + ".dense") + ")");
  } else if (e.kind == "symbolic") {
    W.line(1, "h = x.to(" + code(kFloat32) + ")");
    // models/symbolic_encoder normalise(): (x - offset) * scale per plane.
    const auto pn = models::symbolic_plane_norm(e.symbolic.view(), k.shape[0]);
    std::string off = "[", sc = "[";
    for (size_t c = 0; c < pn.offset.size(); ++c) {
      off += (c ? ", " : "") + num(pn.offset[c]);
      sc += (c ? ", " : "") + num(pn.scale[c]);
    }
    W.line(1, "h = (h - torch.tensor(" + off + "], dtype=" + code(kFloat32) +
                  ", device=h.device).view([-1, 1, 1])) * torch.tensor(" + sc + "], dtype=" + code(kFloat32) +
                  ", device=h.device).view([-1, 1, 1])");
    for (size_t i = 0; i < e.symbolic.channels().size(); ++i)
      W.line(1, "h = torch.relu(" + conv(W, "h", p + ".conv" + std::to_string(i), 1, 1) + ")");
    W.line(1, "return torch.relu(" + linear(W, "torch.flatten(h, 1)", p + ".dense") + ")");
  } else {
    const auto& c = e.camera;
    if (c.crop_height() > 0 || c.crop_width() > 0) {
      // Evaluation crop of models/image_ops center_crop.
      const int64_t oy = (k.shape[1] - c.crop_height()) / 2, ox = (k.shape[2] - c.crop_width()) / 2;
      W.line(1, "x = x.narrow(2, " + std::to_string(oy) + ", " + std::to_string(c.crop_height()) + ").narrow(3, " +
                    std::to_string(ox) + ", " + std::to_string(c.crop_width()) + ")");
    }
    W.line(1, to_unit);
    const std::string rp = p + ".resnet";
    const std::string nk = c.resnet().norm();
    W.line(1, "h = torch.relu(" + norm(W, conv(W, "h", rp + ".conv1", 2, 3), rp + ".bn1", nk, 64) + ")");
    W.line(1, "h = torch.max_pool2d(h, [3, 3], [2, 2], [1, 1], [1, 1], False)");
    const int64_t widths[4] = {64, 128, 256, 512};
    for (int stage = 0; stage < 4; ++stage) {
      for (int j = 0; j < 2; ++j) {
        const int64_t out = widths[stage];
        const int64_t stride = (stage > 0 && j == 0) ? 2 : 1;
        const std::string bp = rp + ".layer" + std::to_string(stage + 1) + "_" + std::to_string(j) + "_";
        W.line(1, "g = torch.relu(" + norm(W, conv(W, "h", bp + "conv1", stride, 1), bp + "bn1", nk, out) + ")");
        W.line(1, "g = " + norm(W, conv(W, "g", bp + "conv2", 1, 1), bp + "bn2", nk, out));
        if (W.has(bp + "downsample.weight"))
          W.line(1, "h = torch.relu(g + " + norm(W, conv(W, "h", bp + "downsample", stride, 0), bp + "downsample_bn", nk, out) + ")");
        else
          W.line(1, "h = torch.relu(g + h)");
      }
    }
    // models/spatial_softmax: expected (x, y) per keypoint map in [-1, 1].
    const std::string sp = p + ".spatial_softmax";
    if (W.has(sp + ".conv.weight")) W.line(1, "h = " + conv(W, "h", sp + ".conv", 1, 0));
    W.line(1, "n = h.size(0)");
    W.line(1, "kp = h.size(1)");
    W.line(1, "hh = h.size(2)");
    W.line(1, "ww = h.size(3)");
    W.line(1, "attn = torch.softmax((h / " + W.w(sp + ".temperature") + ").reshape([n, kp, hh * ww]), -1).reshape([n, kp, hh, ww])");
    W.line(1, "pos_x = torch.linspace(-1.0, 1.0, ww, dtype=" + code(kFloat32) + ", device=h.device)");
    W.line(1, "pos_y = torch.linspace(-1.0, 1.0, hh, dtype=" + code(kFloat32) + ", device=h.device)");
    W.line(1, "kx = (attn.sum(2) * pos_x).sum(-1)");
    W.line(1, "ky = (attn.sum(3) * pos_y).sum(-1)");
    W.line(1, "f = torch.stack([kx, ky], -1).flatten(1)");
    if (W.has(p + ".proj.weight")) W.line(1, "f = " + linear(W, "f", p + ".proj"));
    W.line(1, "return f");
  }
  W.blank();
}

void dtype_name_method(Writer& W) {
  W.line(0, "def _dtype_name(self, x: Tensor) -> str:");
  const std::pair<torch::ScalarType, const char*> names[] = {
      {torch::kUInt8, "uint8"},     {torch::kInt8, "int8"},       {torch::kInt16, "int16"},
      {torch::kInt32, "int32"},     {torch::kInt64, "int64"},     {torch::kFloat16, "float16"},
      {torch::kFloat32, "float32"}, {torch::kFloat64, "float64"}, {torch::kBool, "bool"},
      {torch::kBFloat16, "bfloat16"}};
  for (const auto& [t, n] : names)
    W.line(1, "if x.dtype == " + std::to_string(static_cast<int>(t)) + ":\n" + std::string(8, ' ') + "return \"" + n + "\"");
  W.line(1, "return \"dtype code \" + str(x.dtype)");
  W.blank();
}

std::string fail(const std::string& key, const std::string& expected, const std::string& found_expr, bool with_batch) {
  std::string msg = py_str(std::string(kWhere) + ": " + key + ": expected " + expected);
  if (with_batch) msg += " + \" with B = \" + str(B)";
  return "assert False, " + msg + " + \", found \" + " + found_expr;
}

void check_obs(Writer& W, int ind, const std::vector<models::ObsKeySpec>& spec, const std::string& dict) {
  for (const auto& k : spec) {
    const std::string key = dict + "['" + k.key + "']";
    const std::string want = lead_shape(k.shape);
    const std::string expected = "a " + want + " " + k.dtype + " tensor";
    W.line(ind, "if " + py_str(k.key) + " not in " + dict + ":");
    W.line(ind + 1, fail(key, expected, "\"no such key (keys: \" + str(" + dict + ".keys()) + \")\""));
    const int dtype = k.dtype == "uint8" ? kUInt8 : kFloat32;
    W.line(ind, "x = " + dict + "[" + py_str(k.key) + "]");
    W.line(ind, "if x.shape != " + want + " or x.dtype != " + code(dtype) + ":");
    W.line(ind + 1, fail(key, expected, "\"shape \" + str(x.shape) + \" dtype \" + self._dtype_name(x)", true));
  }
}

void check_vector(Writer& W, int ind, const std::string& name, int dtype, const std::string& spec, bool define_batch) {
  const std::string found = "\"shape \" + str(" + name + ".shape) + \" dtype \" + self._dtype_name(" + name + ")";
  if (define_batch) {
    W.line(ind, "if " + name + ".dim() != 1 or " + name + ".dtype != " + code(dtype) + ":");
    W.line(ind + 1, fail(name, spec, found));
    W.line(ind, "B = " + name + ".size(0)");
    return;
  }
  W.line(ind, "if " + name + ".shape != [B] or " + name + ".dtype != " + code(dtype) + ":");
  W.line(ind + 1, fail(name, spec, found, true));
}

void check_state_key(Writer& W, int ind, const std::string& key, const std::string& want, int dtype,
                     const std::string& spec) {
  W.line(ind, "if " + py_str(key) + " not in state:");
  W.line(ind + 1, fail("state['" + key + "']", spec, "\"no such key (initial_state(B) makes a state)\""));
  W.line(ind, "s = state[" + py_str(key) + "]");
  const std::string shape_test = want.empty() ? "s.dim() != 0" : "s.shape != " + want;
  W.line(ind, "if " + shape_test + " or s.dtype != " + code(dtype) + ":");
  W.line(ind + 1, fail("state['" + key + "']", spec, "\"shape \" + str(s.shape) + \" dtype \" + self._dtype_name(s)",
                       want.find('B') != std::string::npos));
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

void register_common_attributes(torch::jit::Module& m, int64_t format_version, const std::string& preset,
                                const std::string& source, const std::vector<models::ObsKeySpec>& spec,
                                const models::ActionSpec& action) {
  c10::List<std::string> keys, dtypes;
  c10::List<c10::List<int64_t>> shapes;
  for (const auto& k : spec) {
    keys.push_back(k.key);
    dtypes.push_back(k.dtype);
    shapes.push_back(c10::List<int64_t>(k.shape));
  }
  m.register_attribute("cec_format_version", c10::IntType::get(), format_version);
  m.register_attribute("framework_version", c10::StringType::get(), std::string("cec ") + core::version());
  m.register_attribute("preset", c10::StringType::get(), preset);
  m.register_attribute("source", c10::StringType::get(), source);
  m.register_attribute("obs_keys", c10::ListType::ofStrings(), keys);
  m.register_attribute("obs_shapes", c10::ListType::create(c10::ListType::ofInts()), shapes);
  m.register_attribute("obs_dtypes", c10::ListType::ofStrings(), dtypes);
  m.register_attribute("action_discrete", c10::BoolType::get(), action.discrete);
  m.register_attribute("n_actions", c10::IntType::get(), action.n_actions);
  m.register_attribute("action_dim", c10::IntType::get(), action.action_dim);
  m.register_attribute("observation_spec_json", c10::StringType::get(), observation_spec_json(spec));
  m.register_attribute("action_spec_json", c10::StringType::get(), action_spec_json(action));
}

}  // namespace cec::exporting::script
