// What `cec train CONFIG` reads when CONFIG names a baseline's method (DT, AT, BC-RNN, BCQ, CQL): the run's name and
// folder, the data (a curriculum, as CEC's `data:` section, whose episodes are all loaded), the
// loop's options and the chosen method's section. One file per method under scripts/configs/.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "cec/baselines/algorithm.h"
#include "cec/baselines/baseline_trainer.h"
#include "cec/baselines/method_registry.h"
#include "cec/data/sequence_loader.h"
#include "cec/train/train_run.h"
#include "models/obs_spec.h"

namespace cec::baselines {

// True for the methods `cec train` knows besides CEC itself (the registry's names).
bool is_baseline_method(const std::string& method);
// "cec, dt, at, bc_rnn, bcq, cql": every `method` `cec train` accepts, for errors.
std::string train_method_choices();

struct BaselineConfig {
  std::string name = "baseline";  // run folder: <runs_dir>/<name>/
  std::string runs_dir = "runs";
  std::string method;             // a registered method's name (method_registry.h)
  // A curriculum preset (scripts/configs/curricula/*.yaml) read into `data` before this file's own
  // data keys, as for CEC. Every episode of every level is loaded (levels matter to AT's chains,
  // which never mix levels); of the loader keys only obs_keys and hwc_keys apply (the rest are CEC's
  // sequence sampling), and obs_keys defaults to the method's observation keys.
  std::string data_file;
  data::DataOptions data;
  BaselineTrainOptions train;
  // Every registered method's section under the method's name (its options type); `method` says
  // which one trains.
  MethodSections sections;

  std::string run_dir() const;
  // The section of options type O (e.g. options<rc::DtOptions>()).
  template <class O>
  O& options() {
    return sections.get<O>();
  }
  template <class O>
  const O& options() const {
    return sections.get<O>();
  }

  template <class V>
  void fields(V& v) {
    v("name", name);
    v("runs_dir", runs_dir);
    v("method", method);
    v("data_file", data_file);
    v("data", data);
    v("train", train);
    sections.visit(v);
  }
};

// The method name, its section and the loop options; errors name `where` and the key.
void validate(const BaselineConfig& config, const std::string& where);

// The observation keys the configured method reads (per-step shape and dtype).
std::vector<core::ObsSpec> observation_spec(const BaselineConfig& config);
// True for methods trained on (s, a, r, s') transitions (BCQ, CQL): RoboMimic next_obs is loaded.
bool needs_next_obs(const std::string& method);

// The configured method's networks, initialised from train.seed.
std::unique_ptr<Algorithm> make_algorithm(const BaselineConfig& config);

// Loads the training trajectories of `config` and checks them against the method's observation
// and action specs (errors name the file, the episode and the key).
std::vector<Trajectory> load_training_data(const BaselineConfig& config, const std::string& where);

// As train::run_training: resolved_yaml is written as <run_dir>/config.yaml; a folder with
// checkpoints needs `resume`, which continues from the newest one.
train::RunResult run_baseline_training(const BaselineConfig& config, bool resume, const std::string& resolved_yaml,
                                       const std::string& where);

}  // namespace cec::baselines
