// One evaluation with its outputs.
#include "cec/eval/eval_run.h"

#include <cstdio>

#include "cec/core/fs.h"
#include "cec/core/json.h"

namespace cec::eval {

MethodResult run_evaluation(const EvalConfig& config, EvalPolicy& policy, const std::string& source,
                            const std::string& out_dir) {
  const std::string where = "eval config '" + config.name + "'";
  config.eval.validate(where);
  // Builds one env first so that a bad task or difficulty fails before any run starts.
  auto probe = envs::maze::make_env(config.env, where);
  const auto* maze = envs::maze::find_maze_env(*probe);
  double test_difficulty = config.eval.sequencing.test_difficulty;
  if (test_difficulty < 0) test_difficulty = maze ? maze->difficulty() : config.env.difficulty;
  auto make = [&](int) { return envs::maze::make_env(config.env, where); };
  const EvalResult result = evaluate(make, policy, config.eval, test_difficulty);

  core::ensure_dir(out_dir);
  write_episode_csv(result, out_dir + "/episodes.csv");
  MethodResult row{config.label.empty() ? source : config.label, result.score, config.eval.runs, source, result.plain};
  std::string scores = "[";
  for (size_t i = 0; i < result.run_scores.size(); ++i)
    scores += (i ? ", " : "") + std::to_string(result.run_scores[i]);
  scores += "]";
  core::JsonLine summary;
  summary.add("method", row.method)
      .add("source", source)
      .add("task", config.env.task)
      .add("test_difficulty", test_difficulty)
      .add("sequencing", config.eval.sequencing.mode)
      .add("runs", config.eval.runs)
      .add("success_mean", result.score.mean)
      .add("success_std", result.score.std)
      .add_raw("run_scores", scores)
      .add("plain_success_mean", result.plain.mean)
      .add("plain_success_std", result.plain.std)
      .add("policy_steps", result.steps)
      .add("seconds", result.seconds)
      .add("steps_per_s", result.seconds > 0 ? result.steps / result.seconds : 0.0);
  core::atomic_write_text(out_dir + "/summary.json", summary.str() + "\n");
  return row;
}

}  // namespace cec::eval
