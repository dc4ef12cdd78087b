// Validation of an episode before it is written: every array checked against the store's dtypes and
// shapes, and NaN/inf refused with the step, so that a reader never meets a malformed episode.
#include "cec/io/episode.h"

#include <cmath>
#include <set>

#include "cec/core/error.h"
#include "cec/core/non_finite.h"

namespace cec::io {

namespace {

bool storable(torch::ScalarType t) {
  switch (t) {
    case torch::kUInt8: case torch::kInt8: case torch::kInt16: case torch::kInt32:
    case torch::kInt64: case torch::kFloat32: case torch::kFloat64: case torch::kBool:
      return true;
    default:
      return false;
  }
}

}  // namespace

bool is_standard_attr(const std::string& name) {
  static const std::set<std::string> standard = {"task",   "difficulty", "stage_update", "stage_frames",
                                                 "return", "success",    "length",       "seed"};
  return standard.count(name) > 0;
}

void require_finite_steps(const std::string& where, const std::string& key, const torch::Tensor& t,
                          int64_t step_offset) {
  if (const core::NonFinite bad = core::first_non_finite(t))
    fail_input(where, key, "finite values", "NaN or inf at step " + std::to_string(bad.step + step_offset));
}

Episode validated_episode(const std::string& where, int64_t index, const Episode& in) {
  const std::string ep = "episode " + std::to_string(index);
  Episode out;
  out.info = in.info;
  if (!in.rewards.defined() || in.rewards.dim() != 1 || !core::is_float(in.rewards.scalar_type())) {
    fail_input(where, ep + "/rewards", "float32 [T]", core::tensor_desc(in.rewards));
  }
  const int64_t T = in.rewards.size(0);
  if (T == 0) fail_input(where, ep, "an episode of length > 0", "length 0");
  out.rewards = in.rewards.to(torch::kFloat32).contiguous();
  require_finite_steps(where, ep + "/rewards", out.rewards);

  const bool dones_ok = in.dones.defined() && in.dones.dim() == 1 && in.dones.size(0) == T &&
                        !core::is_float(in.dones.scalar_type());
  if (!dones_ok) fail_input(where, ep + "/dones", "bool [" + std::to_string(T) + "]", core::tensor_desc(in.dones));
  out.dones = in.dones.to(torch::kBool).contiguous();

  const torch::Tensor& a = in.actions;
  const bool discrete = a.defined() && a.dim() == 1 && a.size(0) == T && !core::is_float(a.scalar_type()) &&
                        a.scalar_type() != torch::kBool;
  const bool continuous = a.defined() && a.dim() == 2 && a.size(0) == T && a.size(1) > 0 &&
                          core::is_float(a.scalar_type());
  if (!discrete && !continuous) {
    fail_input(where, ep + "/actions",
               "int64 [" + std::to_string(T) + "] or float32 [" + std::to_string(T) + ",A]", core::tensor_desc(a));
  }
  out.actions = (discrete ? a.to(torch::kInt64) : a.to(torch::kFloat32)).contiguous();
  require_finite_steps(where, ep + "/actions", out.actions);

  if (in.obs.empty()) fail_input(where, ep + "/obs", "at least one observation key", "none");
  for (const auto& [key, t] : in.obs) {
    const std::string k = ep + "/obs/" + key;
    if (key.empty() || key.find('/') != std::string::npos || key == ".") {
      fail_input(where, k, "a key name without '/'", "'" + key + "'");
    }
    if (!t.defined() || t.dim() < 1 || t.size(0) != T || !storable(t.scalar_type())) {
      fail_input(where, k, "[" + std::to_string(T) + ",...] of uint8/int/float/bool", core::tensor_desc(t));
    }
    require_finite_steps(where, k, t);
    out.obs[key] = t.contiguous().cpu();
  }
  for (const auto& [key, t] : in.terminal_obs) {
    const std::string k = ep + "/terminal_obs/" + key;
    auto it = out.obs.find(key);
    if (it == out.obs.end()) fail_input(where, k, "a key also in obs", "a key only in terminal_obs");
    std::vector<int64_t> want = it->second.sizes().vec();
    want[0] = 1;
    if (!t.defined() || t.sizes().vec() != want || t.scalar_type() != it->second.scalar_type()) {
      fail_input(where, k, core::dtype_name(it->second.scalar_type()) + " " + core::shape_str(want), core::tensor_desc(t));
    }
    require_finite_steps(where, k, t);
    out.terminal_obs[key] = t.contiguous().cpu();
  }
  for (const auto& [name, v] : in.info.extra) {
    if (is_standard_attr(name) || name.empty()) {
      fail_input(where, ep + " attribute " + name, "an extra attribute name not among the standard ones",
                 "'" + name + "'");
    }
    if (const double* d = std::get_if<double>(&v); d && !std::isfinite(*d)) {
      fail_input(where, ep + " attribute " + name, "a finite number", std::to_string(*d));
    }
  }
  if (!std::isfinite(in.info.difficulty)) fail_input(where, ep + " attribute difficulty", "a finite number", "NaN or inf");
  if (!std::isfinite(in.info.episode_return)) fail_input(where, ep + " attribute return", "a finite number", "NaN or inf");
  out.info.index = index;
  out.info.length = T;
  return out;
}

}  // namespace cec::io
