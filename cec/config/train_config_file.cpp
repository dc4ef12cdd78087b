// `cec train` config files (see train_config_file.h).
#include "cec/config/train_config_file.h"

#include <filesystem>

#include "cec/core/yaml_bind.h"
#include "cec/core/error.h"

namespace cec::config {

namespace {
// Input paths a train config names, resolved against the config file's folder (yaml_bind.h).
const std::vector<std::string> kTrainPathKeys{"data_file", "data.curriculum.data_dir"};

// data_file first, so that the config's own data keys (and overrides) refine the preset.
template <class Config>
void read_data_file(const YAML::Node& root, Config& config, const std::string& file) {
  if (!root["data_file"]) return;
  from_yaml(root["data_file"], config.data_file, "data_file", file);
  if (config.data_file.empty()) return;
  // The curriculum file's data_dir is relative to that file.
  const YAML::Node data = load_with_overrides(config.data_file, {}, {"curriculum.data_dir"});
  from_yaml(data, config.data, "", config.data_file);
}
// The data.loader keys a baseline reads.
bool baseline_loader_key(const std::string& key) { return key == "obs_keys" || key == "hwc_keys"; }

template <class Config>
YAML::Node run_yaml(const Config& config) {
  YAML::Node root = to_yaml(config);
  rewrite_paths(root, kTrainPathKeys,
                [](const std::string& v) { return std::filesystem::absolute(v).lexically_normal().string(); });
  return root;
}
}  // namespace

std::string run_config_yaml(const train::TrainConfig& config) { return dump(run_yaml(config)); }
std::string run_config_yaml(const baselines::BaselineConfig& config) {
  YAML::Node root = run_yaml(config);
  YAML::Node loader(YAML::NodeType::Map);
  for (const auto& kv : root["data"]["loader"])
    if (baseline_loader_key(kv.first.as<std::string>())) loader[kv.first] = kv.second;
  root["data"]["loader"] = loader;
  return dump(root);
}

train::TrainConfig load_train_config(const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node root = load_with_overrides(file, overrides, kTrainPathKeys);
  std::string preset;
  if (root["preset"]) from_yaml(root["preset"], preset, "preset", file);
  train::TrainConfig config = train::TrainConfig::from_preset(preset, file);
  read_data_file(root, config, file);
  from_yaml(root, config, "", file);
  return config;
}

std::string train_method(const std::string& file, const std::vector<std::string>& overrides) {
  const YAML::Node root = load_with_overrides(file, overrides);
  std::string method = train::kCecMethod;
  if (root["method"]) from_yaml(root["method"], method, "method", file);
  return method;
}

AnyTrainConfig load_any_train_config(const std::string& file, const std::vector<std::string>& overrides) {
  const std::string method = train_method(file, overrides);
  AnyTrainConfig out;
  if (method == train::kCecMethod) {
    out.cec = load_train_config(file, overrides);
    train::validate(*out.cec, file);
    return out;
  }
  if (!baselines::is_baseline_method(method))
    fail_input(file, "method", "one of: " + baselines::train_method_choices(), "'" + method + "'");
  out.baseline = load_baseline_config(file, overrides);
  baselines::validate(*out.baseline, file);
  return out;
}

baselines::BaselineConfig load_baseline_config(const std::string& file, const std::vector<std::string>& overrides,
                                               bool run_folder) {
  YAML::Node root = load_with_overrides(file, overrides, kTrainPathKeys);
  // A baseline reads whole episodes (its own sequence length in its section) and takes only the
  // observation keys of data.loader: a sequence-layout key set in the config or on the command
  // line would be silently ignored, so it is refused. (The data_file preset's loader section is
  // CEC's and is not checked: the preset is shared.)
  const YAML::Node loader = root["data"] ? root["data"]["loader"] : YAML::Node();
  if (!run_folder && loader && loader.IsMap())
    for (const auto& kv : loader) {
      const std::string key = kv.first.as<std::string>();
      if (!baseline_loader_key(key))
        fail_input(file, "data.loader." + key,
                   "only data.loader.obs_keys and data.loader.hwc_keys for a baseline (method " +
                       (root["method"] ? root["method"].as<std::string>() : std::string("?")) +
                       "; its sequence length is in its own section)",
                   "data.loader." + key + " set in the config or on the command line");
    }
  baselines::BaselineConfig config;
  read_data_file(root, config, file);
  from_yaml(root, config, "", file);
  return config;
}

}  // namespace cec::config
