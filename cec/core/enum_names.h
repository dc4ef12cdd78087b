// The config-file spelling of enumerations, in one place per enum: a specialisation
//
//   template <> struct EnumNames<DType> { static std::vector<std::pair<DType, const char*>> values(); };
//
// lists every value with its name. The YAML reader (cec/core/yaml_bind.h) accepts exactly those
// names for a field of that enum type and lists them all in its error; the YAML and JSON writers
// write the names back.
#pragma once
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace cec::core {

template <class E>
struct EnumNames;

template <class E, class = void>
struct has_enum_names : std::false_type {};
template <class E>
struct has_enum_names<E, std::void_t<decltype(EnumNames<E>::values())>> : std::true_type {};

template <class E>
const char* enum_name(E e) {
  for (const auto& [v, name] : EnumNames<E>::values())
    if (v == e) return name;
  return "unknown";
}

// An enumeration may also list the names it had before a rename, `static ... former()` in the
// same form as values(): read as the value they name (configs and run folders written before the
// rename keep working), never written and not listed among the choices.
template <class E, class = void>
struct has_former_names : std::false_type {};
template <class E>
struct has_former_names<E, std::void_t<decltype(EnumNames<E>::former())>> : std::true_type {};

template <class E>
std::optional<E> enum_from_name(const std::string& s) {
  for (const auto& [v, name] : EnumNames<E>::values())
    if (s == name) return v;
  if constexpr (has_former_names<E>::value)
    for (const auto& [v, name] : EnumNames<E>::former())
      if (s == name) return v;
  return std::nullopt;
}

// "impala, symbolic, manip": the allowed names, for "expected one of: ..." in errors.
template <class E>
std::string enum_choices() {
  std::string out;
  for (const auto& [v, name] : EnumNames<E>::values()) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

}  // namespace cec::core
