// The baselines' training config, the method registry and the training run.
#include "cec/baselines/baseline_config.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <sstream>

#include "cec/baselines/baseline_export.h"
#include "cec/baselines/dataset.h"
#include "cec/baselines/rc/rc_script.h"
#include "cec/baselines/robomimic/robomimic_script.h"
#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/train/checkpoint.h"
#include "cec/train/train_config.h"

namespace cec::baselines {

namespace fs = std::filesystem;

namespace {

// One entry per baseline, in the order of the paper's tables: what `cec train` and `cec export`
// need of a method beside its own section (its options type, read by BaselineConfig::fields).
struct BaselineMethod {
  std::string name;
  bool transitions;  // trained on (s, a, r, s'): RoboMimic next_obs is loaded
  std::function<void(const BaselineConfig&, const std::string&)> validate;
  std::function<std::vector<core::ObsSpec>(const BaselineConfig&)> observations;
  std::function<int64_t(const BaselineConfig&)> n_actions;  // > 0: discrete actions; 0: continuous
  std::function<std::unique_ptr<Algorithm>(const BaselineConfig&, uint64_t)> make;
  // The trained method's TorchScript export (its algorithm is the one `make` builds).
  std::function<BaselineScript(Algorithm&)> script;
};

// The algorithm `make` built, as its own type (the method table pairs the two).
template <class T>
T& as(Algorithm& algorithm) {
  return dynamic_cast<T&>(algorithm);
}

const std::vector<BaselineMethod>& baseline_methods() {
  using C = const BaselineConfig&;
  static const std::vector<BaselineMethod> methods{
      {rc::kDtMethod, false, [](C c, const std::string& w) { rc::validate(c.dt, w); },
       [](C c) { return c.dt.model.observations; }, [](C c) { return c.dt.model.n_actions; },
       [](C c, uint64_t seed) { return rc::make_dt(c.dt, seed); },
       [](Algorithm& a) { return rc::dt_script(as<rc::Dt>(a)); }},
      {rc::kAtMethod, false, [](C c, const std::string& w) { rc::validate(c.at, w); },
       [](C c) { return c.at.model.observations; }, [](C c) { return c.at.model.n_actions; },
       [](C c, uint64_t seed) { return rc::make_at(c.at, seed); },
       [](Algorithm& a) { return rc::at_script(as<rc::At>(a)); }},
      {robomimic::kBcRnnMethod, false, [](C c, const std::string& w) { robomimic::validate(c.bc_rnn, w); },
       [](C c) { return c.bc_rnn.observations; }, [](C) { return int64_t{0}; },
       [](C c, uint64_t seed) { return robomimic::make_bc_rnn(c.bc_rnn, seed); },
       [](Algorithm& a) { return robomimic::bc_rnn_script(as<robomimic::BcRnn>(a)); }},
      {robomimic::kBcqMethod, true, [](C c, const std::string& w) { robomimic::validate(c.bcq, w); },
       [](C c) { return c.bcq.observations; }, [](C) { return int64_t{0}; },
       [](C c, uint64_t seed) { return robomimic::make_bcq(c.bcq, seed); },
       [](Algorithm& a) { return robomimic::bcq_script(as<robomimic::Bcq>(a)); }},
      {robomimic::kCqlMethod, true, [](C c, const std::string& w) { robomimic::validate(c.cql, w); },
       [](C c) { return c.cql.observations; }, [](C) { return int64_t{0}; },
       [](C c, uint64_t seed) { return robomimic::make_cql(c.cql, seed); },
       [](Algorithm& a) { return robomimic::cql_script(as<robomimic::Cql>(a)); }},
  };
  return methods;
}

const BaselineMethod* find_method(const std::string& name) {
  for (const auto& m : baseline_methods())
    if (m.name == name) return &m;
  return nullptr;
}

// The method of that name, or an input error naming `where` and listing every method `cec train`
// knows.
const BaselineMethod& method_named(const std::string& name, const std::string& where) {
  const BaselineMethod* m = find_method(name);
  if (!m) fail_input(where, "method", "one of: " + train_method_choices(), "'" + name + "'");
  return *m;
}

const BaselineMethod& method_of(const BaselineConfig& config, const std::string& where) {
  return method_named(config.method, where);
}

}  // namespace

bool is_baseline_method(const std::string& method) { return find_method(method) != nullptr; }

// Declared in baseline_export.h; defined here, beside the method table that owns each export.
BaselineScript baseline_script(Algorithm& algorithm) {
  return method_named(algorithm.method(), "export").script(algorithm);
}

std::string train_method_choices() {
  std::string allowed = train::kCecMethod;
  for (const auto& m : baseline_methods()) allowed += ", " + m.name;
  return allowed;
}

std::string BaselineConfig::run_dir() const { return (fs::path(runs_dir) / name).string(); }

void validate(const BaselineConfig& config, const std::string& where) {
  const BaselineMethod& method = method_of(config, where);
  const std::string& n = config.name;
  if (n.empty() || n.find('/') != std::string::npos || n == "." || n == "..")
    fail_input(where, "name", "a run name without '/'", "'" + n + "'");
  validate(config.train, where);
  method.validate(config, where);
}

std::vector<core::ObsSpec> observation_spec(const BaselineConfig& config) {
  const BaselineMethod* m = find_method(config.method);
  return m ? m->observations(config) : std::vector<core::ObsSpec>{};
}

bool needs_next_obs(const std::string& method) {
  const BaselineMethod* m = find_method(method);
  return m && m->transitions;
}

std::unique_ptr<Algorithm> make_algorithm(const BaselineConfig& config) {
  return method_of(config, "baseline config").make(config, static_cast<uint64_t>(config.train.seed));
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
  const int64_t n_actions = method_of(config, where).n_actions(config);
  check_data(data, spec, n_actions, config.method + " in " + where);
  return data;
}

BaselineRunResult run_baseline_training(const BaselineConfig& config, bool resume, const std::string& resolved_yaml,
                                        const std::string& where) {
  validate(config, where);
  BaselineRunResult result;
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
