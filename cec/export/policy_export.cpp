// TorchScript export: the policy's parameters become module attributes; its evaluation step is the
// TorchScript twin the modules write of themselves (models::cec_policy_script), wrapped here in
// the exported interface (input checks, initial_state, forward, ...); metadata as attributes and
// an archive file.
#include "cec/export/policy_export.h"

#include <filesystem>
#include <set>
#include <sstream>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/json.h"
#include "cec/core/zip_check.h"
#include "cec/export/options_json.h"
#include "cec/export/script_writer.h"

namespace fs = std::filesystem;

namespace cec::exporting {
namespace {

using models::CecPolicyImpl;
using models::CecPolicyOptions;

using namespace script;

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

std::string default_preset(const CecPolicyOptions& o) { return o.head() == models::HeadKind::kCategorical ? "maze" : "manip"; }

}  // namespace

std::string policy_source(CecPolicyImpl& policy) {
  const auto& o = policy.options();
  Writer W(policy);
  dtype_name_method(W);
  check_method(W, o);
  models::cec_policy_script(W, o);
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
  m.register_attribute("method", c10::StringType::get(), std::string(models::kCecMethod));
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
  const std::string method = module.hasattr("method") ? str("method") : std::string(models::kCecMethod);
  core::JsonLine j;
  j.add("format", "cec exported policy").add("cec_format_version", module.attr("cec_format_version").toInt());
  j.add("framework_version", str("framework_version")).add("method", method);
  j.add("preset", str("preset")).add("source", str("source"));
  j.add_raw("observation_spec", str("observation_spec_json"));
  j.add_raw("action_spec", str("action_spec_json"));
  if (method == models::kCecMethod) {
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
    std::istringstream in(core::read_verified_archive(path, "an exported policy file (cec export)"));
    m = torch::jit::load(in, torch::kCPU, extra);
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
