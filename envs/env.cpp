// Shared checks of the env interface: describing and validating actions against an ActionSpec.
#include "envs/env.h"

#include <cmath>
#include <cstdio>

#include "cec/core/error.h"

namespace cec::envs {

namespace {
std::string num(float x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", static_cast<double>(x));
  return b;
}
}  // namespace

ActionSpec ActionSpec::discrete(std::vector<std::string> names) {
  ActionSpec a;
  a.num_actions = static_cast<int>(names.size());
  a.names = std::move(names);
  return a;
}

ActionSpec ActionSpec::box(int dim, float low, float high, std::vector<std::string> names) {
  ActionSpec a;
  a.dim = dim;
  a.low.assign(dim, low);
  a.high.assign(dim, high);
  a.names = std::move(names);
  return a;
}

std::string ActionSpec::describe() const {
  std::string s;
  if (!continuous()) {
    s = "an integer in [0, " + std::to_string(num_actions) + "):";
    for (int i = 0; i < num_actions; ++i)
      s += " " + std::to_string(i) + "=" + (i < static_cast<int>(names.size()) ? names[i] : "?");
    return s;
  }
  bool uniform = true;
  for (int i = 1; i < dim; ++i) uniform = uniform && low[i] == low[0] && high[i] == high[0];
  s = std::to_string(dim) + " finite floats";
  if (uniform) {
    s += " in [" + num(low[0]) + ", " + num(high[0]) + "]";
  } else {
    s += ", bounds";
    for (int i = 0; i < dim; ++i) s += " [" + num(low[i]) + ", " + num(high[i]) + "]";
  }
  if (!names.empty()) {
    s += " (";
    for (size_t i = 0; i < names.size(); ++i) s += (i ? " " : "") + names[i];
    s += ")";
  }
  return s;
}

std::string Action::describe() const {
  if (!continuous()) return std::to_string(index);
  std::string s = std::to_string(values.size()) + " floats [";
  for (size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + num(values[i]);
  return s + "]";
}

void check_action(const Spec& spec, const Action& action, const std::string& where) {
  const ActionSpec& a = spec.action;
  bool ok;
  if (!a.continuous()) {
    ok = !action.continuous() && action.index >= 0 && action.index < a.num_actions;
  } else {
    ok = action.continuous() && static_cast<int>(action.values.size()) == a.dim;
    for (float v : action.values) ok = ok && std::isfinite(v);
  }
  if (!ok) fail_input(where, "action", a.describe(), action.describe());
}

}  // namespace cec::envs
