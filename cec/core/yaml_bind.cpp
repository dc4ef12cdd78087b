// YAML <-> typed options structs: the non-template parts.
#include "cec/core/yaml_bind.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

namespace cec::config {

std::string describe_node(const YAML::Node& n) {
  if (!n) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "null";
}

std::string join_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

void apply_override(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    fail_input("command line", "override '" + assignment + "'", "key.sub=value", "no '='");
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) fail_input("command line", "override '" + assignment + "'", "key.sub=value", "an empty key part");
    parts.push_back(part);
  }
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    fail_input("command line", "override '" + key + "'", "a YAML value", "'" + value + "' (" + e.what() + ")");
  }
  // yaml-cpp nodes are handles: walk with fresh handles (reset) so that assignments write through.
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next || next.IsNull() || !next.IsMap()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = parsed;
}

YAML::Node load_with_overrides(const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node root(YAML::NodeType::Map);
  if (!file.empty()) {
    std::ifstream in(file);
    if (!in) fail_input(file, "", "a readable YAML file", "no such file");
    try {
      root = YAML::LoadFile(file);
    } catch (const YAML::Exception& e) {
      fail_input(file, "", "valid YAML", e.what());
    }
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    // A config is a mapping at the top; anything else would reach the binders as yaml-cpp's
    // BadSubscript (found by fuzz_config).
    if (!root.IsMap()) fail_input(file, "", "a mapping of keys at the top (key: value lines)", describe_node(root));
  }
  for (const auto& o : overrides) apply_override(root, o);
  return root;
}

std::string resolve_against(const std::string& file, const std::string& value) {
  namespace fs = std::filesystem;
  if (value.empty() || fs::path(value).is_absolute()) return value;
  const fs::path dir = fs::absolute(fs::path(file)).parent_path();
  return (dir / value).lexically_normal().string();
}

void rewrite_paths(YAML::Node& root, const std::vector<std::string>& path_keys,
                   const std::function<std::string(const std::string&)>& rewrite) {
  for (const auto& key : path_keys) {
    // Walks with fresh handles (reset) and never indexes a missing key (that would create it).
    YAML::Node at;
    at.reset(root);
    std::stringstream ss(key);
    bool found = true;
    for (std::string part; found && std::getline(ss, part, '.');) {
      if (!at.IsMap() || !at[part]) {
        found = false;
        break;
      }
      YAML::Node next = at[part];
      at.reset(next);
    }
    if (found && at.IsScalar() && !at.Scalar().empty()) at = rewrite(at.Scalar());
  }
}

YAML::Node load_with_overrides(const std::string& file, const std::vector<std::string>& overrides,
                               const std::vector<std::string>& path_keys) {
  YAML::Node root = load_with_overrides(file, {});
  if (!file.empty()) rewrite_paths(root, path_keys, [&](const std::string& v) { return resolve_against(file, v); });
  for (const auto& o : overrides) apply_override(root, o);
  return root;
}

std::string dump(const YAML::Node& n) {
  YAML::Emitter out;
  out << n;
  return std::string(out.c_str()) + "\n";
}

}  // namespace cec::config
