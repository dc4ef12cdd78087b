// The one number format of the project's CSV files (metrics.csv of every trainer, the PPO
// learner's, val_loss_by_episode.csv).
#pragma once
#include <string>

namespace cec::core {

// 9 significant digits (%.9g: any float32 reads back exactly, which every loss and statistic
// computed from a float tensor is); an empty cell for NaN ("not measured at this row").
std::string csv_number(double value);

}  // namespace cec::core
