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
#include "cec/core/fs.h"
#include "cec/core/json.h"
#include "cec/export/options_json.h"
#include "cec/export/script_writer.h"
#include "models/resnet18.h"

namespace fs = std::filesystem;

namespace cec::exporting {
namespace {

using models::CecPolicyImpl;
using models::CecPolicyOptions;
using models::ObsKeySpec;

using namespace script;

// The policy's image encoder of key k as `_encode_<index>` (script_writer's emitters).
void image_encoder(Writer& W, const CecPolicyOptions& o, const ObsKeySpec& k, size_t index) {
  ImageEncoderSpec e;
  e.kind = o.encoder();
  e.impala = o.impala();
  e.symbolic = o.symbolic();
  e.camera = o.camera();
  image_encoder_method(W, "_encode_" + std::to_string(index), "encoder_" + k.key, k, e);
}

void check_method(Writer& W, const CecPolicyOptions& o) {
  const auto& t = o.txl();
  const int64_t M = t.max_len(), D = t.hidden();
  const std::string sig = "obs: Dict[str, Tensor], prev_action: Optional[Tensor], first: Tensor, state: Dict[str, Tensor]";
  W.line(0, "def _check(self, " + sig + ") -> int:");
  W.line(1, "# Every input is checked before any work, so an error names the key, the spec and the value.");
  check_vector(W, 1, "first", kBool, "a [B] bool tensor (true at the start of a run)", /*define_batch=*/true);
  check_obs(W, 1, o.observations());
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
  auto state_key = [&](const std::string& key, const std::string& want, int dtype, const std::string& spec) {
    check_state_key(W, 1, key, want, dtype, spec);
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
  dtype_name_method(W);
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
  copy_weights(m, policy, "", used);
  const std::string preset = options.preset.empty() ? default_preset(o) : options.preset;
  register_common_attributes(m, kFormatVersion, preset, options.source, policy.observation_spec(), policy.action_spec());
  m.register_attribute("method", c10::StringType::get(), std::string("cec"));
  m.register_attribute("uses_prev_action", c10::BoolType::get(), o.use_prev_action());
  m.register_attribute("memory_slots", c10::IntType::get(), o.txl().max_len());
  m.register_attribute("layers", c10::IntType::get(), o.txl().layers());
  m.register_attribute("hidden", c10::IntType::get(), o.txl().hidden());
  m.register_attribute("options_json", c10::StringType::get(), options_json(o));
  m.define(policy_source(policy));
  m.eval();
  return m;
}

std::string metadata_json(const torch::jit::Module& module) {
  auto str = [&](const char* name) { return module.attr(name).toStringRef(); };
  const std::string method = module.hasattr("method") ? str("method") : std::string("cec");
  core::JsonLine j;
  j.add("format", "cec exported policy").add("cec_format_version", module.attr("cec_format_version").toInt());
  j.add("framework_version", str("framework_version")).add("method", method);
  j.add("preset", str("preset")).add("source", str("source"));
  j.add_raw("observation_spec", str("observation_spec_json"));
  j.add_raw("action_spec", str("action_spec_json"));
  if (method == "cec") {
    j.add("uses_prev_action", module.attr("uses_prev_action").toBool());
    j.add("memory_slots", module.attr("memory_slots").toInt());
  } else {
    // A baseline (cec/baselines/baseline_export.h): its step interface and evaluation settings.
    j.add("interface", str("interface"));
    j.add_raw("evaluation", str("evaluation_json"));
  }
  j.add_raw("options", str("options_json"));
  return j.str();
}

void save_exported(const torch::jit::Module& module, const std::string& path) {
  const fs::path target(path);
  if (target.has_parent_path() && !fs::exists(target.parent_path()))
    fail_input(path, "", "a file in an existing folder", "no folder " + target.parent_path().string());
  torch::jit::ExtraFilesMap extra{{kMetadataFile, metadata_json(module)}};
  // To memory first, then through atomic_write_text (fsync, rename, a clear error on a full disk).
  std::ostringstream bytes;
  module.save(bytes, extra);
  core::atomic_write_text(path, bytes.str());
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
