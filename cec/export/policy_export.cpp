// TorchScript export: the policy's parameters become module attributes and its evaluation step is
// written out as TorchScript source, layer by layer, from the options (so the source names every
// weight it reads and mirrors models/ one to one); metadata as attributes and an archive file.
#include "cec/export/policy_export.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "cec/core/error.h"
#include "cec/core/json.h"
#include "cec/export/options_json.h"
#include "models/resnet18.h"

namespace fs = std::filesystem;

namespace cec::exporting {
namespace {

using models::CecPolicyImpl;
using models::CecPolicyOptions;
using models::ObsKeySpec;

const char* kWhere = "cec exported policy";
const char* kFrameworkVersion = "cec 0.1.0";
// TorchScript's integer codes of the dtypes (c10::ScalarType), used instead of torch.<dtype> names.
constexpr int kUInt8 = static_cast<int>(torch::kUInt8);
constexpr int kInt64 = static_cast<int>(torch::kInt64);
constexpr int kFloat32 = static_cast<int>(torch::kFloat32);
constexpr int kBool = static_cast<int>(torch::kBool);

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

// "[B, 3, 72, 96]": the spec text of the error messages, and the TorchScript list the shape is
// compared with (B is the batch variable there).
std::string lead_shape(const std::vector<int64_t>& shape) {
  std::string s = "[B";
  for (auto d : shape) s += ", " + std::to_string(d);
  return s + "]";
}

// Attribute name of a native parameter/buffer path ("encoder_rgb.stack0_conv.weight" ->
// "encoder_rgb__stack0_conv__weight"): TorchScript attributes cannot hold dots.
std::string attr_name(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == '.') out += "__";
    else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') out += c;
    else out += '_';
  }
  return out;
}

// The source text under construction plus the set of weights it may refer to.
class Writer {
 public:
  explicit Writer(CecPolicyImpl& policy) {
    for (const auto& p : policy.named_parameters()) names_.insert(p.key());
    for (const auto& b : policy.named_buffers()) names_.insert(b.key());
  }
  // "self.<attr>" for a native weight path; a path the policy does not have is a bug here.
  std::string w(const std::string& path) const {
    check(names_.count(path) > 0, "export_policy: the policy has no weight '" + path + "'");
    return "self." + attr_name(path);
  }
  bool has(const std::string& path) const { return names_.count(path) > 0; }
  void line(int indent, const std::string& text) { out_ << std::string(4 * indent, ' ') << text << "\n"; }
  void blank() { out_ << "\n"; }
  std::string str() const { return out_.str(); }

 private:
  std::set<std::string> names_;
  std::ostringstream out_;
};

std::string linear(const Writer& W, const std::string& x, const std::string& path) {
  const std::string bias = W.has(path + ".bias") ? W.w(path + ".bias") : "None";
  return "torch.linear(" + x + ", " + W.w(path + ".weight") + ", " + bias + ")";
}

std::string layer_norm(const Writer& W, const std::string& x, const std::string& path, int64_t d) {
  return "torch.layer_norm(" + x + ", [" + std::to_string(d) + "], " + W.w(path + ".weight") + ", " +
         W.w(path + ".bias") + ", 1e-05, False)";
}

std::string conv(const Writer& W, const std::string& x, const std::string& path, int64_t stride, int64_t pad) {
  const std::string bias = W.has(path + ".bias") ? W.w(path + ".bias") : "None";
  const std::string s = std::to_string(stride), p = std::to_string(pad);
  return "torch.conv2d(" + x + ", " + W.w(path + ".weight") + ", " + bias + ", [" + s + ", " + s + "], [" + p + ", " +
         p + "], [1, 1], 1)";
}

// An Mlp (models/mlp.h) at `path` with `layers` Linear layers, ReLU between.
void mlp(Writer& W, int ind, const std::string& out, const std::string& in, const std::string& path, int64_t layers) {
  std::string x = in;
  for (int64_t i = 0; i < layers; ++i) {
    const std::string lin = linear(W, x, path + ".linear" + std::to_string(i));
    W.line(ind, out + " = " + (i + 1 < layers ? "torch.relu(" + lin + ")" : lin));
    x = out;
  }
}

// models/resnet18: norm layer in eval mode (BatchNorm running statistics or GroupNorm).
std::string norm(const Writer& W, const std::string& x, const std::string& path, const std::string& kind,
                 int64_t channels) {
  if (kind == "batch")
    return "torch.batch_norm(" + x + ", " + W.w(path + ".weight") + ", " + W.w(path + ".bias") + ", " +
           W.w(path + ".running_mean") + ", " + W.w(path + ".running_var") + ", False, 0.1, 1e-05, False)";
  return "torch.group_norm(" + x + ", " + std::to_string(channels / 16) + ", " + W.w(path + ".weight") + ", " +
         W.w(path + ".bias") + ", 1e-05, False)";
}

void image_encoder(Writer& W, const CecPolicyOptions& o, const ObsKeySpec& k, size_t index) {
  const std::string p = "encoder_" + k.key;
  W.line(0, "def _encode_" + std::to_string(index) + "(self, x: Tensor) -> Tensor:");
  W.line(1, "# obs[" + py_str(k.key) + "] [B, " + std::to_string(k.shape[0]) + ", " + std::to_string(k.shape[1]) +
                ", " + std::to_string(k.shape[2]) + "] -> features [B, F] (models/" +
                (o.encoder() == "impala" ? "impala_cnn" : o.encoder() == "symbolic" ? "symbolic_encoder"
                                                                                    : "resnet_spatial_softmax") +
                ")");
  const bool u8 = k.dtype == "uint8";
  const std::string to_unit = u8 ? "h = x.to(" + std::to_string(kFloat32) + ") / 255.0" : "h = x.to(" + std::to_string(kFloat32) + ")";
  if (o.encoder() == "impala") {
    W.line(1, to_unit);
    for (size_t s = 0; s < o.impala().channels().size(); ++s) {
      const std::string sp = p + ".stack" + std::to_string(s);
      W.line(1, "h = torch.relu(" + conv(W, "h", sp + "_conv", 1, 1) + ")");
      W.line(1, "h = torch.max_pool2d(h, [3, 3], [2, 2], [1, 1], [1, 1], False)");
      for (int64_t b = 0; b < o.impala().blocks(); ++b) {
        const std::string bp = sp + "_block" + std::to_string(b);
        W.line(1, "h = h + torch.relu(" + conv(W, "torch.relu(" + conv(W, "h", bp + "_conv0", 1, 1) + ")", bp + "_conv1", 1, 1) + ")");
      }
    }
    W.line(1, "return torch.relu(" + linear(W, "torch.flatten(h, 1)", p + ".dense") + ")");
  } else if (o.encoder() == "symbolic") {
    W.line(1, "h = x.to(" + std::to_string(kFloat32) + ")");
    // models/symbolic_encoder normalise(): (x - offset) * scale per plane.
    const auto pn = models::symbolic_plane_norm(o.symbolic().view(), k.shape[0]);
    std::string off = "[", sc = "[";
    for (size_t c = 0; c < pn.offset.size(); ++c) {
      off += (c ? ", " : "") + num(pn.offset[c]);
      sc += (c ? ", " : "") + num(pn.scale[c]);
    }
    W.line(1, "h = (h - torch.tensor(" + off + "], dtype=" + std::to_string(kFloat32) +
                  ", device=h.device).view([-1, 1, 1])) * torch.tensor(" + sc + "], dtype=" + std::to_string(kFloat32) +
                  ", device=h.device).view([-1, 1, 1])");
    for (size_t i = 0; i < o.symbolic().channels().size(); ++i)
      W.line(1, "h = torch.relu(" + conv(W, "h", p + ".conv" + std::to_string(i), 1, 1) + ")");
    W.line(1, "return torch.relu(" + linear(W, "torch.flatten(h, 1)", p + ".dense") + ")");
  } else {
    const auto& c = o.camera();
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
    W.line(1, "pos_x = torch.linspace(-1.0, 1.0, ww, dtype=" + std::to_string(kFloat32) + ", device=h.device)");
    W.line(1, "pos_y = torch.linspace(-1.0, 1.0, hh, dtype=" + std::to_string(kFloat32) + ", device=h.device)");
    W.line(1, "kx = (attn.sum(2) * pos_x).sum(-1)");
    W.line(1, "ky = (attn.sum(3) * pos_y).sum(-1)");
    W.line(1, "f = torch.stack([kx, ky], -1).flatten(1)");
    if (W.has(p + ".proj.weight")) W.line(1, "f = " + linear(W, "f", p + ".proj"));
    W.line(1, "return f");
  }
  W.blank();
}

void dtype_name(Writer& W) {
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

// A failing assert (TorchScript's C++ compiler has no exception classes; an assert raises
// "AssertionError: <message>") with the message layout of cec::fail_input:
// "<where>: <key>: expected <expected>[ with B = <B>], found <found_expr>".
std::string fail(const std::string& key, const std::string& expected, const std::string& found_expr,
                 bool with_batch = false) {
  std::string msg = py_str(std::string(kWhere) + ": " + key + ": expected " + expected);
  if (with_batch) msg += " + \" with B = \" + str(B)";
  return "assert False, " + msg + " + \", found \" + " + found_expr;
}

void check_method(Writer& W, const CecPolicyOptions& o) {
  const auto& t = o.txl();
  const int64_t M = t.max_len(), D = t.hidden();
  const std::string sig = "obs: Dict[str, Tensor], prev_action: Optional[Tensor], first: Tensor, state: Dict[str, Tensor]";
  W.line(0, "def _check(self, " + sig + ") -> int:");
  W.line(1, "# Every input is checked before any work, so an error names the key, the spec and the value.");
  W.line(1, "if first.dim() != 1 or first.dtype != " + std::to_string(kBool) + ":");
  W.line(2, fail("first", "a [B] bool tensor (true at the start of a run)",
                 "\"shape \" + str(first.shape) + \" dtype \" + self._dtype_name(first)"));
  W.line(1, "B = first.size(0)");
  for (const auto& k : o.observations()) {
    const std::string key = "obs['" + k.key + "']";
    const std::string spec = "a " + lead_shape(k.shape) + " " + k.dtype + " tensor";
    W.line(1, "if " + py_str(k.key) + " not in obs:");
    W.line(2, fail(key, spec, "\"no such key (keys: \" + str(obs.keys()) + \")\""));
    const std::string want = lead_shape(k.shape);
    const int code = k.dtype == "uint8" ? kUInt8 : kFloat32;
    W.line(1, "x = obs[" + py_str(k.key) + "]");
    W.line(1, "if x.shape != " + want + " or x.dtype != " + std::to_string(code) + ":");
    W.line(2, fail(key, spec, "\"shape \" + str(x.shape) + \" dtype \" + self._dtype_name(x)", true));
  }
  if (o.use_prev_action()) {
    const int64_t n = o.categorical().n_actions();
    const std::string spec = "a [B] int64 tensor in [-1, " + std::to_string(n) + ") (-1 = no previous action)";
    W.line(1, "if prev_action is None:");
    W.line(2, fail("prev_action", spec, "\"None\""));
    W.line(1, "else:");
    W.line(2, "if prev_action.shape != [B] or prev_action.dtype != " + std::to_string(kInt64) + ":");
    W.line(3, fail("prev_action", spec, "\"shape \" + str(prev_action.shape) + \" dtype \" + self._dtype_name(prev_action)",
                   true));
    W.line(2, "if B > 0:");
    W.line(3, "lo = int(prev_action.min())");
    W.line(3, "hi = int(prev_action.max())");
    W.line(3, "if lo < -1 or hi >= " + std::to_string(n) + ":");
    W.line(4, fail("prev_action", spec, "\"values in [\" + str(lo) + \", \" + str(hi) + \"]\""));
  }
  auto state_key = [&](const std::string& key, const std::string& want, int code, const std::string& spec) {
    W.line(1, "if " + py_str(key) + " not in state:");
    W.line(2, fail("state['" + key + "']", spec, "\"no such key (initial_state(B) makes a state)\""));
    W.line(1, "s = state[" + py_str(key) + "]");
    const std::string shape_test = want.empty() ? "s.dim() != 0" : "s.shape != " + want;
    W.line(1, "if " + shape_test + " or s.dtype != " + std::to_string(code) + ":");
    W.line(2, fail("state['" + key + "']", spec, "\"shape \" + str(s.shape) + \" dtype \" + self._dtype_name(s)",
                   !want.empty()));
  };
  const std::string mem = "[B, " + std::to_string(M) + ", " + std::to_string(D) + "]";
  for (int64_t l = 0; l < t.layers(); ++l) {
    for (const char* kv : {"k_", "v_"}) {
      state_key(kv + std::to_string(l), mem, kFloat32, "a " + mem + " float32 tensor");
    }
  }
  state_key("valid", "[B, " + std::to_string(M) + "]", kBool, "a [B, " + std::to_string(M) + "] bool tensor");
  state_key("offset", "", kInt64, "an int64 scalar tensor in [0, " + std::to_string(M) + ")");
  W.line(1, "w = int(state[\"offset\"])");
  W.line(1, "if w < 0 or w >= " + std::to_string(M) + ":");
  W.line(2, fail("state['offset']", "an int64 scalar tensor in [0, " + std::to_string(M) + ")", "str(w)"));
  W.line(1, "return B");
  W.blank();
}

void encode_method(Writer& W, const CecPolicyOptions& o) {
  std::vector<ObsKeySpec> images, low_dim;
  for (const auto& k : o.observations()) (k.is_image() ? images : low_dim).push_back(k);
  auto by_key = [](const ObsKeySpec& a, const ObsKeySpec& b) { return a.key < b.key; };
  std::sort(images.begin(), images.end(), by_key);
  std::sort(low_dim.begin(), low_dim.end(), by_key);
  for (size_t i = 0; i < images.size(); ++i) image_encoder(W, o, images[i], i);

  W.line(0, "def _encode(self, obs: Dict[str, Tensor], prev_action: Optional[Tensor]) -> Tensor:");
  W.line(1, "# models/cec_policy encode(): image features (sorted keys), low-dim (sorted keys), previous action.");
  W.line(1, "feats: List[Tensor] = []");
  for (size_t i = 0; i < images.size(); ++i)
    W.line(1, "feats.append(self._encode_" + std::to_string(i) + "(obs[" + py_str(images[i].key) + "]))");
  for (const auto& k : low_dim) W.line(1, "feats.append(obs[" + py_str(k.key) + "].to(" + std::to_string(kFloat32) + "))");
  if (o.use_prev_action()) {
    W.line(1, "if prev_action is not None:");
    W.line(2, "idx = torch.where(prev_action < 0, torch.full_like(prev_action, " +
                  std::to_string(o.categorical().n_actions()) + "), prev_action)");
    W.line(2, "feats.append(torch.embedding(" + W.w("prev_action.table.weight") + ", idx))");
  }
  W.line(1, "return " + linear(W, "torch.cat(feats, -1)", "in_proj"));
  W.blank();
}

void txl_method(Writer& W, const CecPolicyOptions& o) {
  const auto& t = o.txl();
  const int64_t M = t.max_len(), D = t.hidden(), H = t.heads(), dh = D / H, n = t.n_rel_basis();
  const std::string Ms = std::to_string(M), Ds = std::to_string(D), Hs = std::to_string(H), dhs = std::to_string(dh);
  W.line(0, "def _transformer(self, x: Tensor, first: Tensor, state: Dict[str, Tensor], inplace: bool) -> Tuple[Tensor, Dict[str, Tensor]]:");
  W.line(1, "# models/transformer_xl step(): the new step overwrites ring slot w (the oldest), a `first`");
  W.line(1, "# row forgets every other slot; slot s is (w - s) mod M steps old. Unless inplace, the");
  W.line(1, "# state's tensors are copied first (the memory is then a pure input).");
  W.line(1, "B = x.size(0)");
  W.line(1, "w = int(state[\"offset\"])");
  W.line(1, "valid = state[\"valid\"] if inplace else state[\"valid\"].clone()");
  W.line(1, "valid.masked_fill_(first.unsqueeze(1), 0)");
  W.line(1, "valid.select(1, w).fill_(1)");
  W.line(1, "hidden_mask = valid.logical_not().unsqueeze(1)");
  W.line(1, "age = torch.remainder(torch.arange(" + Ms + ", dtype=" + std::to_string(kInt64) + ", device=x.device).neg() + w, " + Ms + ")");
  for (int64_t l = 0; l < t.layers(); ++l) {
    const std::string p = "transformer.block" + std::to_string(l) + "_", ls = std::to_string(l);
    W.line(1, "# block " + ls + " (release: LN_pre replaces the residual stream; ReLU after W2)");
    W.line(1, "x = " + layer_norm(W, "x", p + "ln_pre", D));
    W.line(1, "h = " + layer_norm(W, "x", p + "ln_attn", D));
    W.line(1, "k_" + ls + " = state[\"k_" + ls + "\"] if inplace else state[\"k_" + ls + "\"].clone()");
    W.line(1, "v_" + ls + " = state[\"v_" + ls + "\"] if inplace else state[\"v_" + ls + "\"].clone()");
    W.line(1, "k_" + ls + ".select(1, w).copy_(" + linear(W, "h", p + "k") + ")");
    W.line(1, "v_" + ls + ".select(1, w).copy_(" + linear(W, "h", p + "v") + ")");
    W.line(1, "q = " + linear(W, "h", p + "q") + ".reshape([B, " + Hs + ", " + dhs + ", 1])");
    W.line(1, "rel = " + linear(W, "h", p + "rel") + ".reshape([B, " + Hs + ", " + std::to_string(n) + "])");
    W.line(1, "bias = torch.matmul(rel, " + W.w(p + "rel_basis") + ").index_select(2, age)");
    W.line(1, "keys = k_" + ls + ".reshape([B, " + Ms + ", " + Hs + ", " + dhs + "]).transpose(1, 2)");
    W.line(1, "logits = torch.matmul(keys, q).squeeze(3) / " + num(static_cast<double>(dh)) + " + bias");
    W.line(1, "probs = torch.softmax(logits.masked_fill(hidden_mask, float(\"-inf\")), 2)");
    W.line(1, "values = v_" + ls + ".reshape([B, " + Ms + ", " + Hs + ", " + dhs + "]).transpose(1, 2)");
    W.line(1, "att = torch.matmul(probs.unsqueeze(2), values).reshape([B, " + Ds + "])");
    W.line(1, "x = x + " + linear(W, "att", p + "proj"));
    W.line(1, "x = x + torch.relu(" +
                  linear(W, "torch.relu(" + linear(W, layer_norm(W, "x", p + "ln_mlp", D), p + "w1") + ")", p + "w2") +
                  ")");
  }
  std::string dict = "{";
  for (int64_t l = 0; l < t.layers(); ++l) {
    const std::string ls = std::to_string(l);
    dict += "\"k_" + ls + "\": k_" + ls + ", \"v_" + ls + "\": v_" + ls + ", ";
  }
  dict += "\"valid\": valid, \"offset\": offset}";
  W.line(1, "if inplace:");
  W.line(2, "offset = state[\"offset\"].fill_((w + 1) % " + Ms + ")");
  W.line(1, "else:");
  W.line(2, "offset = torch.tensor((w + 1) % " + Ms + ", dtype=" + std::to_string(kInt64) + ", device=state[\"offset\"].device)");
  W.line(1, "new_state: Dict[str, Tensor] = " + dict);
  W.line(1, "return x, new_state");
  W.blank();
}

void head_methods(Writer& W, const CecPolicyOptions& o) {
  const int64_t D = o.txl().hidden();
  W.line(0, "def _head(self, y: Tensor) -> Dict[str, Tensor]:");
  W.line(1, "# Post-block of the release (ReLU, LN, Linear, ReLU, LN), then the action head.");
  W.line(1, "h = " + layer_norm(W, "torch.relu(y)", "post_ln0", D));
  W.line(1, "h = " + layer_norm(W, "torch.relu(" + linear(W, "h", "post_linear") + ")", "post_ln1", D));
  if (o.head() == "categorical") {
    mlp(W, 1, "logits", "h", "head.mlp", o.categorical().layers());
    W.line(1, "params: Dict[str, Tensor] = {\"logits\": logits}");
  } else {
    const auto& g = o.gmm();
    const std::string K = std::to_string(g.modes()), A = std::to_string(g.action_dim());
    mlp(W, 1, "m", "h", "head.mean_mlp", g.layers());
    mlp(W, 1, "s", "h", "head.scale_mlp", g.layers());
    mlp(W, 1, "mix", "h", "head.logit_mlp", g.layers());
    W.line(1, "means = torch.tanh(m).reshape([h.size(0), " + K + ", " + A + "])");
    W.line(1, "scales = (torch.softplus(s, 1, 20) + " + num(g.min_scale()) + ").reshape([h.size(0), " + K + ", " + A + "])");
    W.line(1, "params: Dict[str, Tensor] = {\"means\": means, \"scales\": scales, \"mix_logits\": mix}");
  }
  W.line(1, "return params");
  W.blank();

  W.line(0, "def action_of(self, params: Dict[str, Tensor]) -> Tensor:");
  if (o.head() == "categorical") {
    W.line(1, "# Deterministic action: the argmax of the logits (the paper's evaluation).");
    W.line(1, "return params[\"logits\"].argmax(-1)");
  } else {
    const std::string A = std::to_string(o.gmm().action_dim());
    W.line(1, "# Deterministic action: the mean of the most likely mode (docs/export.md).");
    W.line(1, "means = params[\"means\"]");
    W.line(1, "mode = params[\"mix_logits\"].argmax(-1)");
    W.line(1, "pick = mode.reshape([means.size(0), 1, 1]).expand([means.size(0), 1, " + A + "])");
    W.line(1, "return means.gather(1, pick).squeeze(1)");
  }
  W.blank();
}

void public_methods(Writer& W, const CecPolicyOptions& o) {
  const auto& t = o.txl();
  const std::string M = std::to_string(t.max_len()), D = std::to_string(t.hidden());
  const std::string sig = "obs: Dict[str, Tensor], prev_action: Optional[Tensor], first: Tensor, state: Dict[str, Tensor]";
  W.line(0, "def initial_state(self, batch: int) -> Dict[str, Tensor]:");
  W.line(1, "if batch < 1:");
  W.line(2, fail("initial_state(batch)", "a batch >= 1", "str(batch)"));
  W.line(1, "dev = " + W.w("in_proj.weight") + ".device");
  std::string dict = "{";
  for (int64_t l = 0; l < t.layers(); ++l) {
    for (const char* kv : {"k_", "v_"})
      dict += "\"" + std::string(kv) + std::to_string(l) + "\": torch.zeros([batch, " + M + ", " + D + "], dtype=" +
              std::to_string(kFloat32) + ", device=dev), ";
  }
  dict += "\"valid\": torch.zeros([batch, " + M + "], dtype=" + std::to_string(kBool) +
          ", device=dev), \"offset\": torch.tensor(0, dtype=" + std::to_string(kInt64) + ", device=dev)}";
  W.line(1, "state: Dict[str, Tensor] = " + dict);
  W.line(1, "return state");
  W.blank();

  W.line(0, "def _distribution(self, " + sig + ", inplace: bool) -> Tuple[Dict[str, Tensor], Dict[str, Tensor]]:");
  W.line(1, "B = self._check(obs, prev_action, first, state)");
  W.line(1, "y, new_state = self._transformer(self._encode(obs, prev_action), first, state, inplace)");
  W.line(1, "return self._head(y), new_state");
  W.blank();

  W.line(0, "def distribution(self, " + sig + ") -> Tuple[Dict[str, Tensor], Dict[str, Tensor]]:");
  W.line(1, "return self._distribution(obs, prev_action, first, state, False)");
  W.blank();

  W.line(0, "def forward(self, " + sig + ") -> Tuple[Tensor, Dict[str, Tensor]]:");
  W.line(1, "params, new_state = self._distribution(obs, prev_action, first, state, False)");
  W.line(1, "return self.action_of(params), new_state");
  W.blank();

  W.line(0, "def step_inplace(self, " + sig + ") -> Tuple[Tensor, Dict[str, Tensor]]:");
  W.line(1, "# forward() without copying the memory: the new step is written into the state's tensors");
  W.line(1, "# (the returned state holds the same tensors), as the native act() does.");
  W.line(1, "params, new_state = self._distribution(obs, prev_action, first, state, True)");
  W.line(1, "return self.action_of(params), new_state");
  W.blank();
}

std::string default_preset(const CecPolicyOptions& o) { return o.head() == "categorical" ? "maze" : "manip"; }

}  // namespace

std::string policy_source(CecPolicyImpl& policy) {
  const auto& o = policy.options();
  Writer W(policy);
  dtype_name(W);
  check_method(W, o);
  encode_method(W, o);
  txl_method(W, o);
  head_methods(W, o);
  public_methods(W, o);
  return W.str();
}

torch::jit::Module export_policy(CecPolicyImpl& policy, const ExportOptions& options) {
  const auto& o = policy.options();
  torch::jit::Module m("CecExportedPolicy");
  std::set<std::string> used;
  auto add = [&](const std::string& path, const torch::Tensor& t, bool buffer) {
    const std::string name = attr_name(path);
    check(used.insert(name).second, "export_policy: two weights map to the attribute '" + name + "'");
    const torch::Tensor copy = t.detach().clone().contiguous();
    if (buffer) m.register_buffer(name, copy);
    else m.register_parameter(name, copy, false);
  };
  for (const auto& p : policy.named_parameters()) add(p.key(), p.value(), false);
  for (const auto& b : policy.named_buffers()) add(b.key(), b.value(), true);

  const auto spec = policy.observation_spec();
  const auto action = policy.action_spec();
  c10::List<std::string> keys, dtypes;
  c10::List<c10::List<int64_t>> shapes;
  for (const auto& k : spec) {
    keys.push_back(k.key);
    dtypes.push_back(k.dtype);
    shapes.push_back(c10::List<int64_t>(k.shape));
  }
  const std::string preset = options.preset.empty() ? default_preset(o) : options.preset;
  m.register_attribute("cec_format_version", c10::IntType::get(), kFormatVersion);
  m.register_attribute("framework_version", c10::StringType::get(), std::string(kFrameworkVersion));
  m.register_attribute("preset", c10::StringType::get(), preset);
  m.register_attribute("source", c10::StringType::get(), options.source);
  m.register_attribute("obs_keys", c10::ListType::ofStrings(), keys);
  m.register_attribute("obs_shapes", c10::ListType::create(c10::ListType::ofInts()), shapes);
  m.register_attribute("obs_dtypes", c10::ListType::ofStrings(), dtypes);
  m.register_attribute("action_discrete", c10::BoolType::get(), action.discrete);
  m.register_attribute("n_actions", c10::IntType::get(), action.n_actions);
  m.register_attribute("action_dim", c10::IntType::get(), action.action_dim);
  m.register_attribute("uses_prev_action", c10::BoolType::get(), o.use_prev_action());
  m.register_attribute("memory_slots", c10::IntType::get(), o.txl().max_len());
  m.register_attribute("layers", c10::IntType::get(), o.txl().layers());
  m.register_attribute("hidden", c10::IntType::get(), o.txl().hidden());
  m.register_attribute("observation_spec_json", c10::StringType::get(), observation_spec_json(spec));
  m.register_attribute("action_spec_json", c10::StringType::get(), action_spec_json(action));
  m.register_attribute("options_json", c10::StringType::get(), options_json(o));
  m.define(policy_source(policy));
  m.eval();
  return m;
}

std::string metadata_json(const torch::jit::Module& module) {
  auto str = [&](const char* name) { return module.attr(name).toStringRef(); };
  core::JsonLine j;
  j.add("format", "cec exported policy").add("cec_format_version", module.attr("cec_format_version").toInt());
  j.add("framework_version", str("framework_version")).add("preset", str("preset")).add("source", str("source"));
  j.add_raw("observation_spec", str("observation_spec_json"));
  j.add_raw("action_spec", str("action_spec_json"));
  j.add("uses_prev_action", module.attr("uses_prev_action").toBool());
  j.add("memory_slots", module.attr("memory_slots").toInt());
  j.add_raw("options", str("options_json"));
  return j.str();
}

void save_exported(const torch::jit::Module& module, const std::string& path) {
  const fs::path target(path);
  if (target.has_parent_path() && !fs::exists(target.parent_path()))
    fail_input(path, "", "a file in an existing folder", "no folder " + target.parent_path().string());
  const std::string tmp = path + ".tmp";
  torch::jit::ExtraFilesMap extra{{kMetadataFile, metadata_json(module)}};
  module.save(tmp, extra);
  fs::rename(tmp, target);
}

torch::jit::Module load_exported(const std::string& path, std::string* metadata) {
  if (!fs::is_regular_file(path)) fail_input(path, "", "an exported policy file (cec export)", "no such file");
  torch::jit::ExtraFilesMap extra{{kMetadataFile, ""}};
  torch::jit::Module m;
  try {
    m = torch::jit::load(path, torch::kCPU, extra);
  } catch (const c10::Error& e) {
    fail_input(path, "", "a TorchScript archive", std::string("a file torch::jit::load refuses: ") + e.what_without_backtrace());
  }
  if (extra[kMetadataFile].empty() || !m.hasattr("cec_format_version"))
    fail_input(path, kMetadataFile, "the metadata of a cec exported policy", "a TorchScript module without it");
  if (m.attr("cec_format_version").toInt() != kFormatVersion)
    fail_input(path, "cec_format_version", std::to_string(kFormatVersion),
               std::to_string(m.attr("cec_format_version").toInt()));
  if (metadata) *metadata = extra[kMetadataFile];
  m.eval();
  return m;
}

c10::Dict<std::string, torch::Tensor> to_state_dict(const models::TxlState& state) {
  c10::Dict<std::string, torch::Tensor> d;
  for (size_t l = 0; l < state.k_bmd.size(); ++l) {
    d.insert("k_" + std::to_string(l), state.k_bmd[l]);
    d.insert("v_" + std::to_string(l), state.v_bmd[l]);
  }
  d.insert("valid", state.valid_bm);
  d.insert("offset", torch::tensor(state.offset, torch::kInt64).reshape({}));
  return d;
}

models::TxlState from_state_dict(const c10::Dict<std::string, torch::Tensor>& state) {
  models::TxlState s;
  for (size_t l = 0; state.contains("k_" + std::to_string(l)); ++l) {
    s.k_bmd.push_back(state.at("k_" + std::to_string(l)));
    s.v_bmd.push_back(state.at("v_" + std::to_string(l)));
  }
  s.valid_bm = state.at("valid");
  s.offset = state.at("offset").item<int64_t>();
  return s;
}

}  // namespace cec::exporting
