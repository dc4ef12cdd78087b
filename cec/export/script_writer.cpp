// Input checks and metadata shared by the TorchScript exports (script_writer.h): the CEC policy's
// (policy_export.cpp) and the baselines' (cec/baselines/**/_script.cpp).
#include "cec/export/script_writer.h"

#include "cec/core/error.h"
#include "cec/core/version.h"
#include "cec/export/options_json.h"

namespace cec::exporting::script {

std::string lead_shape(const std::vector<int64_t>& shape) {
  std::string s = "[B";
  for (auto d : shape) s += ", " + std::to_string(d);
  return s + "]";
}

void linears(Writer& W, int ind, const std::string& out, const std::string& in, const std::string& path, size_t count) {
  mlp(W, ind, out, in, path, static_cast<int64_t>(count));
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

void check_obs(Writer& W, int ind, const std::vector<core::ObsSpec>& spec, const std::string& dict) {
  for (const auto& k : spec) {
    const std::string key = dict + "['" + k.key + "']";
    const std::string want = lead_shape(k.shape);
    const std::string expected = "a " + want + " " + core::dtype_name(k.dtype) + " tensor";
    W.line(ind, "if " + py_str(k.key) + " not in " + dict + ":");
    W.line(ind + 1, fail(key, expected, "\"no such key (keys: \" + str(" + dict + ".keys()) + \")\""));
    const int dtype = k.dtype == core::DType::kUInt8 ? kUInt8 : kFloat32;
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

void register_common_attributes(torch::jit::Module& m, int64_t format_version, const std::string& preset,
                                const std::string& source, const std::vector<core::ObsSpec>& spec,
                                const models::ActionSpec& action) {
  c10::List<std::string> keys, dtypes;
  c10::List<c10::List<int64_t>> shapes;
  for (const auto& k : spec) {
    keys.push_back(k.key);
    dtypes.push_back(core::dtype_name(k.dtype));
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
