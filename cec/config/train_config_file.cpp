// `cec train` config files (see train_config_file.h).
#include "cec/config/train_config_file.h"

#include <filesystem>

#include "cec/config/yaml_bind.h"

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
template <class Config>
std::string run_yaml(const Config& config) {
  YAML::Node root = to_yaml(config);
  rewrite_paths(root, kTrainPathKeys,
                [](const std::string& v) { return std::filesystem::absolute(v).lexically_normal().string(); });
  return dump(root);
}
}  // namespace

std::string run_config_yaml(const train::TrainConfig& config) { return run_yaml(config); }
std::string run_config_yaml(const baselines::BaselineConfig& config) { return run_yaml(config); }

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
  std::string method = "cec";
  if (root["method"]) from_yaml(root["method"], method, "method", file);
  return method;
}

baselines::BaselineConfig load_baseline_config(const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node root = load_with_overrides(file, overrides, kTrainPathKeys);
  baselines::BaselineConfig config;
  read_data_file(root, config, file);
  from_yaml(root, config, "", file);
  return config;
}

}  // namespace cec::config
