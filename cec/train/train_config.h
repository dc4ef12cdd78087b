// Everything `cec train CONFIG` reads: the run's name and folder, the policy, the data (the
// curricular loader, or synthetic sequences for smoke runs), and the trainer options.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "cec/core/enum_names.h"
#include "cec/data/sequence_loader.h"
#include "cec/train/synthetic_source.h"
#include "cec/train/trainer_options.h"
#include "models/cec_policy.h"

namespace cec::train {

// CEC's method name (models/cec_policy.h).
inline constexpr const char* kCecMethod = models::kCecMethod;

// Where a run's batches come from: the `data` section's curricular sequences (loader) or
// generated ones (`synthetic`: smoke runs, trainer benchmarks).
enum class DataSource { kLoader, kSynthetic };

struct TrainConfig {
  std::string name = "train";    // run folder: <runs_dir>/<name>/
  std::string runs_dir = "runs";
  // kCecMethod (this config); the baselines' methods are read as baselines::BaselineConfig.
  std::string method = kCecMethod;
  // "maze" or "manip": starting values of policy, data.loader and train before the file's keys
  // apply (the paper's appendix values); empty = the structs' own defaults (maze).
  std::string preset;
  DataSource source = DataSource::kLoader;
  // A YAML file with `curriculum:` and `loader:` (scripts/configs/curricula/*.yaml) read into
  // `data` before this config's own `data` keys apply; empty = none.
  std::string data_file;
  models::CecPolicyOptions policy = models::CecPolicyOptions::maze();
  data::DataOptions data;
  SyntheticSourceOptions synthetic;
  TrainerOptions train;
  // TensorBoard scalars beside metrics.csv (events.out.tfevents.* in the run folder).
  bool tensorboard = true;

  std::string run_dir() const;
  // The starting values of a preset; fails naming `where` for an unknown name.
  static TrainConfig from_preset(const std::string& preset, const std::string& where);

  template <class V>
  void fields(V& v) {
    v("name", name);
    v("runs_dir", runs_dir);
    v("method", method);
    v("preset", preset);
    v("source", source);
    v("data_file", data_file);
    v("policy", policy);
    v("data", data);
    v("synthetic", synthetic);
    v("train", train);
    v("tensorboard", tensorboard);
  }
};

// Cross-checks the sections against each other (chunk length within the policy's context, the
// synthetic observation and actions matching the policy's specs, ...); errors name `where`.
void validate(const TrainConfig& config, const std::string& where);

}  // namespace cec::train

namespace cec::core {
template <>
struct EnumNames<train::DataSource> {
  static std::vector<std::pair<train::DataSource, const char*>> values() {
    return {{train::DataSource::kLoader, "loader"}, {train::DataSource::kSynthetic, "synthetic"}};
  }
};
}  // namespace cec::core
