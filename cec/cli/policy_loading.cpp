// Loads a trained policy for evaluation.
#include "cec/cli/policy_loading.h"

#include <filesystem>

#include "cec/config/yaml_bind.h"
#include "cec/core/error.h"
#include "cec/eval/cec_eval_policy.h"
#include "cec/eval/ppo_eval_policy.h"
#include "cec/train/checkpoint.h"
#include "cec/train/train_config.h"

namespace fs = std::filesystem;

namespace cec::cli {

models::CecPolicy load_cec_policy(const std::string& run_or_checkpoint, std::string* checkpoint_used) {
  std::string checkpoint = run_or_checkpoint;
  fs::path run_dir;
  if (fs::is_directory(run_or_checkpoint)) {
    run_dir = run_or_checkpoint;
    const auto latest = train::latest_checkpoint((run_dir / "checkpoints").string());
    if (!latest) fail_input(run_or_checkpoint, "checkpoints/", "at least one checkpoint", "none");
    checkpoint = *latest;
  } else if (fs::is_regular_file(run_or_checkpoint)) {
    run_dir = fs::path(run_or_checkpoint).parent_path().parent_path();
  } else {
    fail_input(run_or_checkpoint, "", "a CEC run folder or checkpoint file", "no such file or folder");
  }
  const std::string config_path = (run_dir / "config.yaml").string();
  if (!fs::exists(config_path))
    fail_input(run_or_checkpoint, "config.yaml", "the run's resolved config beside checkpoints/",
               "no " + config_path);
  const auto config = config::load_options<train::TrainConfig>(config_path, {});
  models::CecPolicy policy(config.policy);
  train::load_model_weights(checkpoint, *policy);
  if (checkpoint_used) *checkpoint_used = checkpoint;
  return policy;
}

std::unique_ptr<eval::EvalPolicy> load_eval_policy(const std::string& kind, const std::string& path,
                                                   bool reset_each_episode, const std::string& label,
                                                   std::string* resolved_path, bool greedy, uint64_t seed,
                                                   bool gmm_mode) {
  if (kind == "cec") {
    std::string used;
    auto policy = load_cec_policy(path, &used);
    if (resolved_path) *resolved_path = used;
    return std::make_unique<eval::CecEvalPolicy>(policy, reset_each_episode, label.empty() ? used : label, greedy,
                                                  seed, gmm_mode);
  }
  if (kind == "ppo") {
    std::string file = path;
    if (fs::is_directory(path)) file = (fs::path(path) / "policy_final.pt").string();
    if (!fs::exists(file)) fail_input(path, "policy", "a PPO policy file or run folder with policy_final.pt", "none");
    if (resolved_path) *resolved_path = file;
    return std::make_unique<eval::PpoEvalPolicy>(rl::PpoPolicy::load(file), label.empty() ? file : label, greedy, seed);
  }
  fail_input("eval config", "policy", "one of: cec, ppo", "'" + kind + "'");
}

}  // namespace cec::cli
