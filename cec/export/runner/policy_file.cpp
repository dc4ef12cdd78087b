#include "cec/export/runner/policy_file.h"

#include <filesystem>
#include <sstream>

#include "cec/core/error.h"
#include "cec/core/zip_check.h"

namespace cec::runner {

namespace {

// Observation tensors of a policy are images or vectors: at most 3 dims, none above this.
constexpr int64_t kMaxDim = 4096;
constexpr int64_t kMaxActions = 1 << 20;

const char* const kNeeded[] = {"obs_keys", "obs_shapes", "obs_dtypes", "action_discrete", "n_actions", "action_dim",
                               "preset"};

[[noreturn]] void bad(const std::string& path, const std::string& attr, const std::string& expected,
                      const c10::IValue& found) {
  fail_input(path, attr, expected, "a value of type " + found.tagKind());
}

std::string get_string(const torch::jit::Module& m, const std::string& path, const char* attr) {
  const c10::IValue v = m.attr(attr);
  if (!v.isString()) bad(path, attr, "a string", v);
  return v.toStringRef();
}

int64_t get_int(const torch::jit::Module& m, const std::string& path, const char* attr) {
  const c10::IValue v = m.attr(attr);
  if (!v.isInt()) bad(path, attr, "an integer", v);
  return v.toInt();
}

bool get_bool(const torch::jit::Module& m, const std::string& path, const char* attr) {
  const c10::IValue v = m.attr(attr);
  if (!v.isBool()) bad(path, attr, "a boolean", v);
  return v.toBool();
}

std::vector<std::string> get_strings(const torch::jit::Module& m, const std::string& path, const char* attr) {
  const c10::IValue v = m.attr(attr);
  if (!v.isList()) bad(path, attr, "a list of strings", v);
  std::vector<std::string> out;
  for (const c10::IValue& e : v.toListRef()) {
    if (!e.isString()) bad(path, attr, "a list of strings", e);
    out.push_back(e.toStringRef());
  }
  return out;
}

std::vector<std::vector<int64_t>> get_shapes(const torch::jit::Module& m, const std::string& path, const char* attr) {
  const c10::IValue v = m.attr(attr);
  if (!v.isList()) bad(path, attr, "a list of shapes (lists of integers)", v);
  std::vector<std::vector<int64_t>> out;
  for (const c10::IValue& e : v.toListRef()) {
    if (!e.isIntList()) bad(path, attr, "a list of shapes (lists of integers)", e);
    std::vector<int64_t> shape = e.toIntVector();
    if (shape.empty() || shape.size() > 3)
      fail_input(path, attr, "shapes of 1 to 3 dims", std::to_string(shape.size()) + " dims");
    for (int64_t d : shape)
      if (d < 1 || d > kMaxDim)
        fail_input(path, attr, "dims in [1, " + std::to_string(kMaxDim) + "]", std::to_string(d));
    out.push_back(std::move(shape));
  }
  return out;
}

}  // namespace

PolicySpec read_spec(const torch::jit::Module& m, const std::string& path) {
  PolicySpec s;
  try {
    s.baseline = m.hasattr("interface") && m.hasattr("method") && get_string(m, path, "method") != "cec";
    for (const char* a : kNeeded)
      if (!m.hasattr(a)) fail_input(path, a, "the metadata of a cec exported policy", "a module without it");
    if (!s.baseline && !m.hasattr("uses_prev_action"))
      fail_input(path, "uses_prev_action", "the metadata of a cec exported policy", "a module without it");
    if (m.hasattr("method")) s.method = get_string(m, path, "method");
    s.keys = get_strings(m, path, "obs_keys");
    s.dtypes = get_strings(m, path, "obs_dtypes");
    s.shapes = get_shapes(m, path, "obs_shapes");
    s.discrete = get_bool(m, path, "action_discrete");
    s.uses_prev_action = !s.baseline && get_bool(m, path, "uses_prev_action");
    s.n_actions = get_int(m, path, "n_actions");
    s.action_dim = get_int(m, path, "action_dim");
    s.preset = get_string(m, path, "preset");
  } catch (const c10::Error& e) {
    fail_input(path, "metadata", "the attributes of a cec exported policy", e.what_without_backtrace());
  }
  if (s.keys.empty()) fail_input(path, "obs_keys", "at least one observation key", "none");
  if (s.dtypes.size() != s.keys.size() || s.shapes.size() != s.keys.size())
    fail_input(path, "obs_shapes, obs_dtypes", "one entry per key of obs_keys (" + std::to_string(s.keys.size()) + ")",
               std::to_string(s.shapes.size()) + " shapes and " + std::to_string(s.dtypes.size()) + " dtypes");
  for (const std::string& d : s.dtypes)
    if (d != "uint8" && d != "float32") fail_input(path, "obs_dtypes", "uint8 or float32", "'" + d + "'");
  if (s.discrete && (s.n_actions < 1 || s.n_actions > kMaxActions))
    fail_input(path, "n_actions", "a count in [1, " + std::to_string(kMaxActions) + "] for discrete actions",
               std::to_string(s.n_actions));
  if (!s.discrete && (s.action_dim < 1 || s.action_dim > kMaxDim))
    fail_input(path, "action_dim", "a size in [1, " + std::to_string(kMaxDim) + "] for continuous actions",
               std::to_string(s.action_dim));
  return s;
}

LoadedPolicy load_policy_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail_input(path, "", "a file written by `cec export`", "no such file");
  torch::jit::ExtraFilesMap extra{{"cec_metadata.json", ""}};
  LoadedPolicy p;
  const std::string bytes = core::read_verified_archive(path, "a TorchScript file written by `cec export`");
  try {
    std::istringstream in(bytes);
    p.module = torch::jit::load(in, torch::kCPU, extra);
    p.module.eval();
  } catch (const c10::Error& e) {
    fail_input(path, "", "a TorchScript file written by `cec export`", e.what_without_backtrace());
  } catch (const std::exception& e) {
    fail_input(path, "", "a TorchScript file written by `cec export`", e.what());
  }
  p.spec = read_spec(p.module, path);
  return p;
}

c10::IValue call_method(torch::jit::Module& m, const std::string& path, const std::string& method,
                        std::vector<c10::IValue> inputs) {
  try {
    return m.get_method(method)(std::move(inputs));
  } catch (const c10::Error& e) {
    fail_input(path, method, "a method of a cec exported policy that runs on its own spec's inputs",
               e.what_without_backtrace());
  }
}

Stepper::Stepper(torch::jit::Module& m, const PolicySpec& spec, std::string p)
    : module(m), path(std::move(p)), uses_prev(spec.uses_prev_action), baseline(spec.baseline),
      state(call_method(m, path, "initial_state", {int64_t{1}})) {}

torch::Tensor Stepper::step(const c10::Dict<std::string, torch::Tensor>& obs) {
  const torch::Tensor first_b = torch::full({1}, first, torch::kBool);
  std::vector<c10::IValue> in =
      baseline ? std::vector<c10::IValue>{obs, torch::full({1}, reward), torch::full({1}, episode_start, torch::kBool),
                                          first_b, state}
               : std::vector<c10::IValue>{obs, uses_prev ? c10::IValue(prev) : c10::IValue(), first_b, state};
  const c10::IValue out = call_method(module, path, "forward", std::move(in));
  if (!out.isTuple() || out.toTupleRef().elements().size() != 2 || !out.toTupleRef().elements()[0].isTensor())
    fail_input(path, "forward", "an (action tensor, state) tuple", "a value of type " + out.tagKind());
  state = out.toTupleRef().elements()[1];
  first = false;
  episode_start = false;
  return out.toTupleRef().elements()[0].toTensor();
}

}  // namespace cec::runner
