// The baselines' training config and the training run.
#include "cec/baselines/baseline_config.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "cec/baselines/baseline_export.h"
#include "cec/baselines/dataset.h"
#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/train/checkpoint.h"
#include "cec/train/train_config.h"

namespace cec::baselines {

namespace fs = std::filesystem;

namespace {

// The method of that name, or an input error naming `where` and listing every method `cec train`
// knows.
const MethodEntry& method_named(const std::string& name, const std::string& where) {
  const MethodEntry* m = find_method(name);
  if (!m) fail_input(where, "method", "one of: " + train_method_choices(), "'" + name + "'");
  return *m;
}

const MethodEntry& method_of(const BaselineConfig& config, const std::string& where) {
  return method_named(config.method, where);
}

}  // namespace

bool is_baseline_method(const std::string& method) { return find_method(method) != nullptr; }

// Declared in baseline_export.h; each method's entry owns its export.
BaselineScript baseline_script(Algorithm& algorithm) {
  return method_named(algorithm.method(), "export").script(algorithm);
}

std::string train_method_choices() {
  std::string allowed = train::kCecMethod;
  for (const auto& m : registered_methods()) allowed += ", " + m.name;
  return allowed;
}

std::string BaselineConfig::run_dir() const { return (fs::path(runs_dir) / name).string(); }

void validate(const BaselineConfig& config, const std::string& where) {
  const MethodEntry& method = method_of(config, where);
  const std::string& n = config.name;
  if (n.empty() || n.find('/') != std::string::npos || n == "." || n == "..")
    fail_input(where, "name", "a run name without '/'", "'" + n + "'");
  validate(config.train, where);
  method.validate(config.sections.at(method.name), where);
}

std::vector<core::ObsSpec> observation_spec(const BaselineConfig& config) {
  const MethodEntry* m = find_method(config.method);
  return m ? m->observations(config.sections.at(m->name)) : std::vector<core::ObsSpec>{};
}

bool needs_next_obs(const std::string& method) {
  const MethodEntry* m = find_method(method);
  return m && m->transitions;
}

std::unique_ptr<Algorithm> make_algorithm(const BaselineConfig& config) {
  const MethodEntry& m = method_of(config, "baseline config");
  return m.make(config.sections.at(m.name), static_cast<uint64_t>(config.train.seed));
}

namespace {

std::string shape_text(torch::IntArrayRef s) {
  std::ostringstream o;
  o << s;
  return o.str();
}

// The trajectories against the method's specs: every observation key with its per-step shape
// and dtype, actions of the method's kind.
// n_actions > 0: discrete actions in [0, n_actions); otherwise continuous.
void check_data(const std::vector<Trajectory>& data, const std::vector<core::ObsSpec>& spec, int64_t n_actions,
                const std::string& where) {
  const bool discrete = n_actions > 0;
  for (const auto& t : data) {
    for (const auto& k : spec) {
      const auto it = t.obs.find(k.key);
      if (it == t.obs.end()) fail_input(t.source, "obs/" + k.key, "the key " + where + " reads", "no such key");
      const torch::Tensor& x = it->second;
      const std::vector<int64_t> step_shape(x.sizes().begin() + 1, x.sizes().end());
      const auto dtype = core::to_torch(k.dtype);
      if (step_shape != k.shape || x.scalar_type() != dtype)
        fail_input(t.source, "obs/" + k.key, core::dtype_name(k.dtype) + (" " + shape_text(k.shape)) + " per step (" + where + ")",
                   std::string(c10::toString(x.scalar_type())) + " " + shape_text(step_shape));
    }
    const bool is_int = !t.actions.is_floating_point();
    if (is_int != discrete)
      fail_input(t.source, "actions", discrete ? "discrete (integer) actions" : "continuous (float) actions",
                 is_int ? "integer actions" : "float actions");
    if (discrete && t.length() > 0) {
      const int64_t lo = t.actions.min().item<int64_t>(), hi = t.actions.max().item<int64_t>();
      if (lo < 0 || hi >= n_actions)
        fail_input(t.source, "actions", "indices in [0, " + std::to_string(n_actions) + ") (" + where + ")",
                   "values in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
  }
}

}  // namespace

std::vector<Trajectory> load_training_data(const BaselineConfig& config, const std::string& where) {
  const auto spec = observation_spec(config);
  data::ObsPreprocessing prep;
  prep.keys = config.data.loader.obs_keys;
  if (prep.keys.empty())
    for (const auto& k : spec) prep.keys.push_back(k.key);
  prep.hwc_keys = config.data.loader.hwc_keys;
  const auto curriculum = curricula::resolve_curriculum(config.data.curriculum, where);
  std::vector<Trajectory> data = load_trajectories(curriculum, prep, needs_next_obs(config.method));
  const MethodEntry& method = method_of(config, where);
  const int64_t n_actions = method.n_actions(config.sections.at(method.name));
  check_data(data, spec, n_actions, config.method + " in " + where);
  return data;
}

train::RunResult run_baseline_training(const BaselineConfig& config, bool resume, const std::string& resolved_yaml,
                                        const std::string& where) {
  validate(config, where);
  train::RunResult result;
  result.run_dir = config.run_dir();
  const std::string ckpt_dir = (fs::path(result.run_dir) / "checkpoints").string();
  train::require_new_run(result.run_dir, config.name, resume, where);
  const std::vector<Trajectory> data = load_training_data(config, where);
  spdlog::info("{}: {}", config.method, describe(data));
  core::ensure_dir(result.run_dir);
  core::atomic_write_text((fs::path(result.run_dir) / "config.yaml").string(), resolved_yaml);

  std::unique_ptr<Algorithm> algorithm = make_algorithm(config);
  algorithm->prepare(data);
  BaselineTrainer trainer(*algorithm, config.train, result.run_dir);
  if (resume) {
    if (trainer.resume())
      spdlog::info("resuming {} from step {}", result.run_dir, trainer.steps_done());
    else
      spdlog::info("no checkpoint in {}: starting from step 0", ckpt_dir);
  }
  result.start_step = trainer.steps_done();
  trainer.run(data);
  result.steps_done = trainer.steps_done();
  return result;
}

}  // namespace cec::baselines
