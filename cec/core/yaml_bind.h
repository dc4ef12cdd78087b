// YAML <-> typed options structs, in one place. An options struct lists its fields once:
//
//   template <class V> void fields(V& v) { v("hidden", hidden_); v("layers", layers_); }
//
// (plain members or TORCH_ARG members alike). `from_yaml` fills a struct from a node and fails on
// an unknown key or a wrong type with the key's full path and the list of valid keys; `to_yaml`
// writes the resolved values back (the run folder's config.yaml).
#pragma once
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "cec/core/enum_names.h"
#include "cec/core/error.h"

namespace cec::config {

template <class T, class = void>
struct has_fields : std::false_type {};
struct FieldProbe {
  template <class U>
  void operator()(const char*, U&) {}
};
template <class T>
struct has_fields<T, std::void_t<decltype(std::declval<T&>().fields(std::declval<FieldProbe&>()))>>
    : std::true_type {};

// A type that reads and writes its own node (a type-erased options section, e.g. a registered
// method's: cec/baselines/method_registry.h): read_yaml(node, path, source), to_yaml_node().
template <class T, class = void>
struct has_yaml_io : std::false_type {};
template <class T>
struct has_yaml_io<T, std::void_t<decltype(std::declval<T&>().read_yaml(std::declval<const YAML::Node&>(),
                                                                          std::declval<const std::string&>(),
                                                                          std::declval<const std::string&>())),
                                  decltype(std::declval<const T&>().to_yaml_node())>> : std::true_type {};

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};

// std::optional<T>: a key that may be left out (or null) to mean "not set": the field's own
// default rule decides (written back as null).
template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};

template <class T>
std::string type_name() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean (true/false)";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else if constexpr (std::is_enum_v<T>) return "one of: " + core::enum_choices<T>();
  else if constexpr (is_vector<T>::value) return "a list of " + type_name<typename T::value_type>();
  else if constexpr (is_optional<T>::value) return type_name<typename T::value_type>() + " or left out";
  else return "a mapping";
}

std::string describe_node(const YAML::Node& n);
std::string join_path(const std::string& path, const std::string& key);

template <class T>
void from_yaml(const YAML::Node& node, T& out, const std::string& path, const std::string& source);

template <class T>
void scalar_from_yaml(const YAML::Node& node, T& out, const std::string& path, const std::string& source) {
  auto bad = [&] { fail_input(source, "config key '" + path + "'", type_name<T>(), describe_node(node)); };
  if (!node.IsScalar()) bad();
  try {
    if constexpr (std::is_same_v<T, bool>) {
      out = node.as<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      // yaml-cpp accepts "1.5" as an int on some versions; require an exact integer literal.
      const std::string s = node.Scalar();
      size_t pos = 0;
      const long long v = std::stoll(s, &pos, 0);
      if (pos != s.size()) bad();
      out = static_cast<T>(v);
    } else if constexpr (std::is_enum_v<T>) {
      // An enumeration by name (core::EnumNames<T>), e.g. dtype: uint8.
      const auto v = core::enum_from_name<T>(node.Scalar());
      if (!v) bad();
      out = *v;
    } else if constexpr (std::is_floating_point_v<T>) {
      const std::string s = node.Scalar();
      // YAML 1.2's special floats, as yaml-cpp writes them (e.g. an unset target return, NaN).
      if (s == ".nan" || s == ".NaN" || s == ".NAN") {
        out = std::numeric_limits<T>::quiet_NaN();
        return;
      }
      if (s == ".inf" || s == "+.inf" || s == "-.inf" || s == ".Inf" || s == "+.Inf" || s == "-.Inf") {
        out = (s[0] == '-' ? -1 : 1) * std::numeric_limits<T>::infinity();
        return;
      }
      size_t pos = 0;
      const double v = std::stod(s, &pos);
      if (pos != s.size()) bad();
      out = static_cast<T>(v);
    } else {
      out = node.as<std::string>();
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception&) {
    bad();
  }
}

template <class T>
struct Reader {
  const YAML::Node& node;
  std::string path, source;
  std::set<std::string> known;
  std::vector<std::string> order;
  template <class U>
  void operator()(const char* key, U& field) {
    known.insert(key);
    order.push_back(key);
    const YAML::Node child = node[key];
    if (child && !child.IsNull()) from_yaml(child, field, join_path(path, key), source);
  }
};

template <class T>
void from_yaml(const YAML::Node& node, T& out, const std::string& path, const std::string& source) {
  if constexpr (has_yaml_io<T>::value) {
    out.read_yaml(node, path, source);
  } else if constexpr (has_fields<T>::value) {
    if (!node.IsMap())
      fail_input(source, "config key '" + (path.empty() ? std::string("<root>") : path) + "'", "a mapping",
                 describe_node(node));
    Reader<T> r{node, path, source, {}, {}};
    out.fields(r);
    for (const auto& kv : node) {
      // A key that is itself a list or mapping (`{[a, b]: 1}`) is no config key (found by fuzz_config).
      if (!kv.first.IsScalar())
        fail_input(source, "a key under '" + (path.empty() ? std::string("<root>") : path) + "'", "a key name",
                   describe_node(kv.first));
      const std::string key = kv.first.Scalar();
      if (!r.known.count(key)) {
        std::string valid;
        for (const auto& k : r.order) valid += (valid.empty() ? "" : ", ") + k;
        fail_input(source, "unknown config key '" + join_path(path, key) + "'", "one of: " + valid,
                   "'" + key + "'");
      }
    }
  } else if constexpr (is_optional<T>::value) {
    typename T::value_type value{};
    from_yaml(node, value, path, source);
    out = value;
  } else if constexpr (is_vector<T>::value) {
    if (!node.IsSequence()) fail_input(source, "config key '" + path + "'", type_name<T>(), describe_node(node));
    out.clear();
    for (size_t i = 0; i < node.size(); ++i) {
      typename T::value_type item{};
      from_yaml(node[i], item, path + "[" + std::to_string(i) + "]", source);
      out.push_back(std::move(item));
    }
  } else {
    scalar_from_yaml(node, out, path, source);
  }
}

struct Writer {
  YAML::Node node;
  template <class U>
  void operator()(const char* key, U& field);
};

template <class T>
YAML::Node to_yaml(const T& value) {
  if constexpr (has_yaml_io<T>::value) {
    return value.to_yaml_node();
  } else if constexpr (has_fields<T>::value) {
    Writer w{YAML::Node(YAML::NodeType::Map)};
    const_cast<T&>(value).fields(w);
    return w.node;
  } else if constexpr (is_vector<T>::value) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (const auto& item : value) n.push_back(to_yaml(item));
    return n;
  } else if constexpr (is_optional<T>::value) {
    return value ? to_yaml(*value) : YAML::Node(YAML::NodeType::Null);
  } else if constexpr (std::is_enum_v<T>) {
    return YAML::Node(std::string(core::enum_name(value)));
  } else {
    return YAML::Node(value);
  }
}

template <class U>
void Writer::operator()(const char* key, U& field) {
  node[key] = to_yaml(field);
}

// Applies "a.b.c=value" to the tree (creating maps on the way); the value is parsed as YAML.
void apply_override(YAML::Node& root, const std::string& assignment);
// Loads a YAML file, applies overrides; errors name the file.
YAML::Node load_with_overrides(const std::string& file, const std::vector<std::string>& overrides);
// The same, with the input paths a config file names resolved against that file's folder: every
// relative string at one of `path_keys` (dotted, e.g. "data.curriculum.data_dir") *in the file*
// becomes an absolute, normalised path before the overrides apply, so a config works from any
// working directory. Overrides are command-line values: relative to the working directory, as
// given. Absolute paths and absent keys are left alone.
YAML::Node load_with_overrides(const std::string& file, const std::vector<std::string>& overrides,
                               const std::vector<std::string>& path_keys);
// Replaces every non-empty string at one of `path_keys` (dotted) by rewrite(string); absent keys
// are left alone (and not created).
void rewrite_paths(YAML::Node& root, const std::vector<std::string>& path_keys,
                   const std::function<std::string(const std::string&)>& rewrite);
// `value` (a path written in `file`) resolved against the folder of `file`: absolute, normalised.
std::string resolve_against(const std::string& file, const std::string& value);
std::string dump(const YAML::Node& n);

// Loads FILE (may be empty for "defaults only") with overrides into T.
template <class T>
T load_options(const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node root = load_with_overrides(file, overrides);
  T out{};
  from_yaml(root, out, "", file.empty() ? std::string("command line") : file);
  return out;
}

}  // namespace cec::config
