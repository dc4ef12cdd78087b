// Options -> JSON through the fields() visitors of the options structs.
#include "cec/export/options_json.h"

#include <cstdio>
#include <type_traits>
#include <utility>

#include "cec/core/json.h"

namespace cec::exporting {
namespace {

template <class T, class = void>
struct has_fields : std::false_type {};

struct JsonObject;

template <class T>
std::string to_json(const T& value);

// Collects "key": value pairs while a fields() visitor walks a struct.
struct JsonObject {
  std::string body;
  template <class T>
  void operator()(const char* key, T& value) {
    if (!body.empty()) body += ", ";
    body += core::json_escape(key) + ": " + to_json(value);
  }
};

template <class T>
struct has_fields<T, std::void_t<decltype(std::declval<T&>().fields(std::declval<JsonObject&>()))>> : std::true_type {};

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

template <class T>
std::string to_json(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_integral_v<T>) {
    return std::to_string(value);
  } else if constexpr (std::is_floating_point_v<T>) {
    return number(static_cast<double>(value));
  } else if constexpr (std::is_same_v<T, std::string>) {
    return core::json_escape(value);
  } else if constexpr (is_vector<T>::value) {
    std::string out = "[";
    for (size_t i = 0; i < value.size(); ++i) out += (i ? ", " : "") + to_json(value[i]);
    return out + "]";
  } else {
    static_assert(has_fields<T>::value, "options_json: a field type without fields()");
    T copy = value;  // fields() is non-const
    JsonObject obj;
    copy.fields(obj);
    return "{" + obj.body + "}";
  }
}

}  // namespace

std::string options_json(const models::CecPolicyOptions& options) { return to_json(options); }

std::string observation_spec_json(const std::vector<models::ObsKeySpec>& spec) { return to_json(spec); }

std::string action_spec_json(const models::ActionSpec& spec) {
  core::JsonLine j;
  j.add("discrete", spec.discrete);
  if (spec.discrete) j.add("n_actions", spec.n_actions);
  else j.add("action_dim", spec.action_dim).add("low", -1.0).add("high", 1.0);
  return j.str();
}

}  // namespace cec::exporting
