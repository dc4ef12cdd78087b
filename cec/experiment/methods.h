// Every method `cec train` trains, as peers behind one interface: CEC (its trainer in cec/train)
// and each method of the registry (cec/baselines/method_registry.h: the paper's baselines and any
// registered from outside the library). An entry trains a config of its method into its run
// folder, builds a trained run's model from its checkpoint, makes the run's evaluation policy and
// writes its TorchScript export (loaded back and checked against the native model). `cec train`,
// `cec eval`, `cec export` and the run loader (experiment::load_run, the runner's too) dispatch
// through find_trained_method() rather than by comparing method names. Both kinds train through
// the one loop (train::TrainingLoop).
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cec/config/train_config_file.h"
#include "cec/eval/eval_policy.h"
#include "cec/experiment/policy_loading.h"

namespace cec::experiment {

struct TrainedMethod {
  std::string name;
  // Whether PolicySettings::reset_each_episode may be set (CEC); a method with its own memory rule
  // refuses it before its weights are read.
  bool takes_memory_rule = false;
  // Trains `config` (read from `file` by config::load_any_train_config) into its run folder;
  // returns the line `cec train` prints ("trained <run>...: steps A -> B"), empty on a
  // data-parallel job's other ranks.
  std::function<std::string(const config::AnyTrainConfig& config, bool resume, const std::string& file)> train;
  // Fills run.cec or run.baseline from run.files' checkpoint.
  std::function<void(TrainedRun& run)> load;
  // The loaded run's evaluation policy (it takes the model from the run).
  std::function<std::unique_ptr<eval::EvalPolicy>(TrainedRun& run, const PolicySettings& settings)> eval_policy;
  // Writes the loaded run's TorchScript export to `out` (preset: the metadata's name, empty = the
  // default), loads it back and checks its first step against the native model (a cec::Error
  // beyond 1e-4); returns the JSON line `cec export` prints.
  std::function<std::string(TrainedRun& run, const std::string& out, const std::string& preset)> export_run;
};

// CEC, then every method of the registry in its order.
std::vector<TrainedMethod> trained_methods();
// The method `name`; an input error naming `where`'s key `method` and listing the methods this
// binary has otherwise.
TrainedMethod find_trained_method(const std::string& name, const std::string& where);
// The method of a config read by config::load_any_train_config.
std::string train_config_method(const config::AnyTrainConfig& config);

}  // namespace cec::experiment
