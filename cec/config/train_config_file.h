// Reads a `cec train` config file as the command does: the preset's starting values, then the
// curriculum file named by data_file, then the file's own keys and the key=value overrides.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "cec/baselines/baseline_config.h"
#include "cec/train/train_config.h"

namespace cec::config {

// Errors name the file and the key. Does not validate the cross-section rules (train::validate).
train::TrainConfig load_train_config(const std::string& file, const std::vector<std::string>& overrides);

// The config's `method` after the overrides: "cec" when absent, else as written (validated by the
// loader of that method).
std::string train_method(const std::string& file, const std::vector<std::string>& overrides);

// The same reading for the baselines (method dt, at, bc_rnn, bcq, cql): data_file first, then the
// file's keys and the overrides. Does not validate (baselines::validate). A data.loader key other
// than obs_keys and hwc_keys in the file or the overrides is an input error naming it (a baseline
// does not read it); the data_file preset's loader section (CEC's) is not checked, nor, with
// run_folder = true, a run folder's config.yaml (runs written before this check kept every key).
baselines::BaselineConfig load_baseline_config(const std::string& file, const std::vector<std::string>& overrides,
                                               bool run_folder = false);

// A `cec train` config of either kind, as the command reads it: `method` decides (absent: cec; a
// name outside the method registry is an input error listing every method), then that kind's
// loader and its validation (train::validate / baselines::validate). Exactly one member is set.
struct AnyTrainConfig {
  std::optional<train::TrainConfig> cec;
  std::optional<baselines::BaselineConfig> baseline;
};
AnyTrainConfig load_any_train_config(const std::string& file, const std::vector<std::string>& overrides);

// The YAML a run folder keeps (config.yaml): the config with its input paths (data_file,
// data.curriculum.data_dir) made absolute against the working directory, so that `cec train
// RUN/config.yaml` reads the same data from any directory (a relative path there would be read
// against the run folder).
std::string run_config_yaml(const train::TrainConfig& config);
// A baseline's: data.loader holds only the keys it reads (obs_keys, hwc_keys).
std::string run_config_yaml(const baselines::BaselineConfig& config);

}  // namespace cec::config
