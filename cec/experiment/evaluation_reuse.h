// Evaluations resume like the other stages (docs/evaluation.md): an evaluation folder remembers
// what produced its summary.json (evaluated.yaml: the resolved evaluation config and the policy
// file it read, with the file's size and modification time). The same evaluation again reuses the
// summary without loading the policy; anything else is evaluated again.
#pragma once
#include <functional>
#include <string>

#include "cec/eval/eval_run.h"

namespace cec::experiment {

// What makes an evaluation the same as an earlier one, as YAML text.
std::string evaluation_key(const eval::EvalConfig& config, const std::string& policy_file);

// DIR's result: its summary.json's row when `allow_reuse` and DIR/evaluated.yaml equals `key`
// (`reused` set true); else `evaluate()` (which writes DIR's summary.json), with DIR's old
// evaluated.yaml removed before and `key` written after when `write_key` (false on the non-lead
// ranks of a distributed job, which write nothing).
eval::MethodResult evaluate_or_reuse(const std::string& dir, const std::string& key,
                                     const std::function<eval::MethodResult()>& evaluate, bool allow_reuse = true,
                                     bool write_key = true, bool* reused = nullptr);

// One evaluation as `cec eval` and the experiment runner perform it: the policy at `path` (of
// config.policy's kind: a run folder, a checkpoint, a PPO policy file or run folder) loaded with
// the config's memory rule, label, greedy, seed and GMM settings (load_eval_policy) and evaluated
// into DIR (eval::run_evaluation, `path` as the summary's source), or DIR's earlier result reused
// (evaluate_or_reuse, keyed by the config and the policy file `path` resolves to). A non-empty
// record_store also writes the evaluation's episodes, labelled by the exploring demonstrator, to
// that store (run_evaluation's labelled recording); such an evaluation is never a reused one.
eval::MethodResult evaluate_config(const eval::EvalConfig& config, const std::string& path, const std::string& dir,
                                   bool allow_reuse = true, bool write_key = true, bool* reused = nullptr,
                                   const std::string& record_store = "");

}  // namespace cec::experiment
