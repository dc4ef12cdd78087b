// JSON text of the policy options and specs stored in an exported policy: an options struct is
// walked through its fields() visitor, so every hyperparameter is recorded without a YAML library
// (JSON is also valid YAML flow syntax, so the text pastes into a `policy:` block or a method's
// section of a baseline config).
#pragma once
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "cec/core/enum_names.h"
#include "cec/core/json.h"
#include "models/cec_policy.h"

namespace cec::exporting {

namespace detail {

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

template <class T, class = void>
struct has_fields : std::false_type {};
template <class T>
struct has_fields<T, std::void_t<decltype(std::declval<T&>().fields(std::declval<JsonObject&>()))>> : std::true_type {};

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};

// NaN / infinite as null (JSON has no such numbers), else the shortest form that reads back exactly.
inline std::string number(double v) { return core::json_number(v); }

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
  } else if constexpr (std::is_enum_v<T>) {
    return core::json_escape(core::enum_name(value));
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

}  // namespace detail

// Any options struct with a fields() visitor (CecPolicyOptions, a baseline's DtOptions, ...),
// nested structs and lists included. A NaN or infinite number is written as null.
template <class T>
std::string fields_json(const T& options) {
  return detail::to_json(options);
}

// {"observations": [...], "encoder": "impala", ...}: every field of CecPolicyOptions, nested.
std::string options_json(const models::CecPolicyOptions& options);
// [{"key": "rgb", "shape": [3, 72, 96], "dtype": "uint8"}, ...] in the policy's spec order.
std::string observation_spec_json(const std::vector<core::ObsSpec>& spec);
// {"discrete": true, "n_actions": 7} or {"discrete": false, "action_dim": 7, "low": -1, "high": 1}.
std::string action_spec_json(const models::ActionSpec& spec);

}  // namespace cec::exporting
