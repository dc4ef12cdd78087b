#include "cec/experiment/evaluation_reuse.h"

#include <filesystem>

#include "cec/core/yaml_bind.h"
#include "cec/core/fs.h"
#include "cec/eval/summary.h"
#include "cec/experiment/policy_loading.h"

namespace cec::experiment {

std::string evaluation_key(const eval::EvalConfig& config, const std::string& policy_file) {
  YAML::Node n;
  n["eval"] = config::to_yaml(config);
  n["policy_file"] = policy_file;
  std::error_code error;
  const auto size = std::filesystem::file_size(policy_file, error);
  n["policy_bytes"] = error ? int64_t{-1} : static_cast<int64_t>(size);
  const auto time = std::filesystem::last_write_time(policy_file, error);
  n["policy_mtime_ns"] = error ? int64_t{-1} : static_cast<int64_t>(time.time_since_epoch().count());
  return config::dump(n);
}

namespace {
// A marker written before a rename of the eval config's names describes the same evaluation:
// `policy: cec` (PolicyKind's former name) reads as `policy: trained`. The marker holds the
// config under `eval:` (evaluation_key), so the key is the one line "  policy: <name>".
std::string with_current_names(std::string marker) {
  for (const auto& [kind, former] : core::EnumNames<eval::PolicyKind>::former()) {
    const std::string old_line = std::string("\n  policy: ") + former + "\n";
    const size_t at = marker.find(old_line);
    if (at != std::string::npos)
      marker.replace(at, old_line.size(), std::string("\n  policy: ") + core::enum_name(kind) + "\n");
  }
  return marker;
}
}  // namespace

eval::MethodResult evaluate_or_reuse(const std::string& dir, const std::string& key,
                                     const std::function<eval::MethodResult()>& evaluate, bool allow_reuse,
                                     bool write_key, bool* reused) {
  const std::string summary = dir + "/summary.json", marker = dir + "/evaluated.yaml";
  const bool same =
      allow_reuse && core::file_exists(summary) && core::file_exists(marker) && with_current_names(core::read_text(marker)) == key;
  if (reused) *reused = same;
  if (same) return eval::read_summary(summary).result();
  // The old marker goes first: it must not outlive the summary it described (this evaluation
  // replaces that summary, and may be killed before it writes its own marker).
  if (write_key && core::file_exists(marker)) std::filesystem::remove(marker);
  eval::MethodResult row = evaluate();
  if (write_key) core::atomic_write_text(marker, key);
  return row;
}

eval::MethodResult evaluate_config(const eval::EvalConfig& config, const std::string& path, const std::string& dir,
                                   bool allow_reuse, bool write_key, bool* reused,
                                   const std::string& record_store) {
  return evaluate_or_reuse(
      dir, evaluation_key(config, resolve_policy_file(config.policy, path)),
      [&] {
        auto policy = load_eval_policy(config.policy, path, config.reset_each_episode, config.label, nullptr,
                                       config.greedy, config.eval.seed, config.gmm_eval == eval::GmmEval::kMode);
        return eval::run_evaluation(config, *policy, path, dir, record_store);
      },
      allow_reuse && record_store.empty(), write_key, reused);
}

}  // namespace cec::experiment
