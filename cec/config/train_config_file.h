// Reads a `cec train` config file as the command does: the preset's starting values, then the
// curriculum file named by data_file, then the file's own keys and the key=value overrides.
#pragma once
#include <string>
#include <vector>

#include "cec/train/train_config.h"

namespace cec::config {

// Errors name the file and the key. Does not validate the cross-section rules (train::validate).
train::TrainConfig load_train_config(const std::string& file, const std::vector<std::string>& overrides);

}  // namespace cec::config
