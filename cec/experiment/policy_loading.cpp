// Loads a trained policy for evaluation.
#include "cec/experiment/policy_loading.h"

#include <filesystem>

#include "cec/config/train_config_file.h"
#include "cec/core/yaml_bind.h"
#include "cec/core/error.h"
#include "cec/eval/ppo_eval_policy.h"
#include "cec/experiment/methods.h"
#include "cec/train/checkpoint.h"
#include "cec/train/train_config.h"

namespace fs = std::filesystem;

namespace cec::experiment {

namespace {

// The run folder and checkpoint file of a run folder or checkpoint path.
std::pair<fs::path, std::string> run_and_checkpoint(const std::string& run_or_checkpoint, const std::string& what) {
  if (fs::is_directory(run_or_checkpoint)) {
    const auto latest = train::latest_checkpoint((fs::path(run_or_checkpoint) / "checkpoints").string());
    if (!latest) fail_input(run_or_checkpoint, "checkpoints/", "at least one checkpoint", "none");
    return {run_or_checkpoint, *latest};
  }
  if (fs::is_regular_file(run_or_checkpoint))
    return {fs::path(run_or_checkpoint).parent_path().parent_path(), run_or_checkpoint};
  fail_input(run_or_checkpoint, "", what, "no such file or folder");
}

std::string run_config_path(const std::string& run_or_checkpoint, const fs::path& run_dir) {
  const std::string config_path = (run_dir / "config.yaml").string();
  if (!fs::exists(config_path))
    fail_input(run_or_checkpoint, "config.yaml", "the run's resolved config beside checkpoints/",
               "no " + config_path);
  return config_path;
}

// The method a training run was trained with (its config.yaml's `method`, "cec" when absent).
std::string run_method(const std::string& config_path) { return config::train_method(config_path, {}); }

}  // namespace

RunFiles find_run(const std::string& run_or_checkpoint) {
  const auto [run_dir, checkpoint] = run_and_checkpoint(run_or_checkpoint, "a training run folder or checkpoint file");
  RunFiles f;
  f.run_dir = run_dir.string();
  f.checkpoint = checkpoint;
  f.config = run_config_path(run_or_checkpoint, run_dir);
  f.method = run_method(f.config);
  return f;
}

TrainedRun load_run(const RunFiles& files) {
  TrainedRun run;
  run.files = files;
  find_trained_method(files.method, files.config).load(run);
  return run;
}

std::unique_ptr<baselines::Algorithm> load_baseline_algorithm(const std::string& run_or_checkpoint,
                                                              std::string* checkpoint_used) {
  // The typed views check the method before any weight is read.
  const RunFiles files = find_run(run_or_checkpoint);
  if (files.method == train::kCecMethod)
    fail_input(files.config, "method", "a baseline's run", "a run of " + files.method);
  TrainedRun run = load_run(files);
  if (checkpoint_used) *checkpoint_used = files.checkpoint;
  return std::move(run.baseline);
}

models::CecPolicy load_cec_policy(const std::string& run_or_checkpoint, std::string* checkpoint_used) {
  const RunFiles files = find_run(run_or_checkpoint);
  if (files.method != train::kCecMethod)
    fail_input(run_or_checkpoint, "config.yaml method", "a CEC run", "a run of " + files.method);
  TrainedRun run = load_run(files);
  if (checkpoint_used) *checkpoint_used = files.checkpoint;
  return *run.cec;
}

const std::vector<PolicySource>& policy_sources() {
  static const std::vector<PolicySource> sources = [] {
    PolicySource trained;
    trained.kind = eval::PolicyKind::kTrained;
    trained.resolve = [](const std::string& path) {
      return run_and_checkpoint(path, "a run folder or checkpoint file").second;
    };
    trained.load = [](const std::string& path, const PolicySettings& s, std::string* resolved_path) {
      const RunFiles files = find_run(path);
      const TrainedMethod method = find_trained_method(files.method, files.config);
      // A baseline's memory follows its method's evaluation rule (docs/baselines.md); a value
      // given here would be dropped without a word.
      if (!method.takes_memory_rule && s.reset_each_episode)
        fail_input(files.checkpoint, "reset_each_episode",
                   "left out for a baseline run (DT, AT, BC-RNN, BCQ and CQL keep their methods' own memory rules)",
                   *s.reset_each_episode ? "true" : "false");
      TrainedRun run = load_run(files);
      if (resolved_path) *resolved_path = files.checkpoint;
      PolicySettings named = s;
      if (named.name.empty()) named.name = files.checkpoint;
      return method.eval_policy(run, named);
    };
    PolicySource ppo;
    ppo.kind = eval::PolicyKind::kPpo;
    ppo.resolve = [](const std::string& path) {
      const std::string file = fs::is_directory(path) ? (fs::path(path) / "policy_final.pt").string() : path;
      if (!fs::exists(file)) fail_input(path, "policy", "a PPO policy file or run folder with policy_final.pt", "none");
      return file;
    };
    ppo.load = [resolve = ppo.resolve](const std::string& path, const PolicySettings& s,
                                       std::string* resolved_path) -> std::unique_ptr<eval::EvalPolicy> {
      const std::string file = resolve(path);
      if (resolved_path) *resolved_path = file;
      return std::make_unique<eval::PpoEvalPolicy>(rl::PpoPolicy::load(file), s.name.empty() ? file : s.name, s.greedy,
                                                    s.seed, s.reset_each_episode.value_or(true));
    };
    return std::vector<PolicySource>{trained, ppo};
  }();
  return sources;
}

const PolicySource& policy_source(eval::PolicyKind kind) {
  for (const auto& source : policy_sources())
    if (source.kind == kind) return source;
  throw Error(std::string("no policy source of kind ") + core::enum_name(kind));
}

std::string resolve_policy_file(eval::PolicyKind kind, const std::string& path) {
  return policy_source(kind).resolve(path);
}

std::unique_ptr<eval::EvalPolicy> load_eval_policy(eval::PolicyKind kind, const std::string& path,
                                                   std::optional<bool> reset_each_episode, const std::string& label,
                                                   std::string* resolved_path, bool greedy, uint64_t seed,
                                                   bool gmm_mode) {
  return policy_source(kind).load(path, PolicySettings{reset_each_episode, label, greedy, seed, gmm_mode},
                                  resolved_path);
}

}  // namespace cec::experiment
