// The baselines' training config, the method registry and the training run.
#include "cec/baselines/baseline_config.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "cec/baselines/dataset.h"
#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/train/checkpoint.h"

namespace cec::baselines {

namespace fs = std::filesystem;

const std::vector<std::string>& method_names() {
  static const std::vector<std::string> names{"dt", "at", "bc_rnn", "bcq", "cql"};
  return names;
}

bool is_baseline_method(const std::string& method) {
  const auto& n = method_names();
  return std::find(n.begin(), n.end(), method) != n.end();
}

std::string BaselineConfig::run_dir() const { return (fs::path(runs_dir) / name).string(); }

void validate(const BaselineConfig& config, const std::string& where) {
  if (!is_baseline_method(config.method)) {
    std::string allowed = "cec";
    for (const auto& m : method_names()) allowed += ", " + m;
    fail_input(where, "method", "one of: " + allowed, "'" + config.method + "'");
  }
  const std::string& n = config.name;
  if (n.empty() || n.find('/') != std::string::npos || n == "." || n == "..")
    fail_input(where, "name", "a run name without '/'", "'" + n + "'");
  validate(config.train, where);
  if (config.method == "dt") rc::validate(config.dt, where);
  if (config.method == "at") rc::validate(config.at, where);
  if (config.method == "bc_rnn") robomimic::validate(config.bc_rnn, where);
  if (config.method == "bcq") robomimic::validate(config.bcq, where);
  if (config.method == "cql") robomimic::validate(config.cql, where);
}

std::vector<core::ObsSpec> observation_spec(const BaselineConfig& config) {
  if (config.method == "dt") return config.dt.model.observations;
  if (config.method == "at") return config.at.model.observations;
  if (config.method == "bc_rnn") return config.bc_rnn.observations;
  if (config.method == "bcq") return config.bcq.observations;
  if (config.method == "cql") return config.cql.observations;
  return {};
}

bool needs_next_obs(const std::string& method) { return method == "bcq" || method == "cql"; }

std::unique_ptr<Algorithm> make_algorithm(const BaselineConfig& config) {
  const auto seed = static_cast<uint64_t>(config.train.seed);
  if (config.method == "dt") return rc::make_dt(config.dt, seed);
  if (config.method == "at") return rc::make_at(config.at, seed);
  if (config.method == "bc_rnn") return robomimic::make_bc_rnn(config.bc_rnn, seed);
  if (config.method == "bcq") return robomimic::make_bcq(config.bcq, seed);
  if (config.method == "cql") return robomimic::make_cql(config.cql, seed);
  fail_input("baseline config", "method", "a baseline method", "'" + config.method + "'");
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
  const int64_t n_actions = config.method == "dt"   ? config.dt.model.n_actions
                            : config.method == "at" ? config.at.model.n_actions
                                                    : 0;
  check_data(data, spec, n_actions, config.method + " in " + where);
  return data;
}

BaselineRunResult run_baseline_training(const BaselineConfig& config, bool resume, const std::string& resolved_yaml,
                                        const std::string& where) {
  validate(config, where);
  BaselineRunResult result;
  result.run_dir = config.run_dir();
  const std::string ckpt_dir = (fs::path(result.run_dir) / "checkpoints").string();
  if (!resume && !train::list_checkpoints(ckpt_dir).empty())
    fail_input(where, "name", "a new run name, or --resume to continue the run",
               "'" + config.name + "' whose folder " + result.run_dir + " already holds checkpoints");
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
