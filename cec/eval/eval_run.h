// One evaluation as `cec eval` and the quickstart perform it: the env from maze options, the
// evaluator, and the run folder's outputs (episodes.csv, summary.json, the printed table row).
#pragma once
#include <memory>
#include <string>

#include "cec/eval/evaluator.h"
#include "cec/eval/report.h"
#include "envs/maze/maze_env.h"

namespace cec::eval {

struct EvalConfig {
  std::string name = "eval";  // output folder: <runs_dir>/<name>/
  std::string runs_dir = "runs";
  std::string policy = "cec";  // cec (a trained CEC/baseline run) | ppo (an RL oracle)
  // cec only: wipe the memory at every episode start (baselines trained without cross-episodic
  // attention); CEC keeps the memory for the whole run.
  bool reset_each_episode = false;
  std::string label;  // method name in tables; empty = the checkpoint path
  // true: argmax actions for CEC, baselines and RL oracles alike (the release's evaluation, used by
  // every table); false: actions sampled from each policy, as the PPO agents acted while recording.
  bool greedy = true;
  envs::maze::MazeEnvOptions env;
  EvaluatorOptions eval;

  template <class V>
  void fields(V& v) {
    v("name", name);
    v("runs_dir", runs_dir);
    v("policy", policy);
    v("reset_each_episode", reset_each_episode);
    v("label", label);
    v("greedy", greedy);
    v("env", env);
    v("eval", eval);
  }
};

// Evaluates `policy` on config.env and writes <out_dir>/episodes.csv and summary.json.
// The test difficulty is eval.sequencing.test_difficulty, or the env's when that is < 0.
MethodResult run_evaluation(const EvalConfig& config, EvalPolicy& policy, const std::string& source,
                            const std::string& out_dir);

}  // namespace cec::eval
