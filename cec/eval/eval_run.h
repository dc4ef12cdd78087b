// One evaluation as `cec eval` and the quickstart perform it: the env of either suite (maze tasks
// from `env`, Lift/Can from `manip`), the evaluator, an optional video of run 0, and the run
// folder's outputs (episodes.csv, summary.json, the printed table row).
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cec/eval/eval_modes.h"
#include "cec/eval/evaluator.h"
#include "cec/eval/report.h"
#include "envs/manip/manip_task_env.h"
#include "envs/maze/maze_env.h"

namespace cec::eval {

struct EvalConfig {
  std::string name = "eval";  // output folder: <runs_dir>/<name>/
  std::string runs_dir = "runs";
  PolicyKind policy = PolicyKind::kTrained;  // cec (a trained CEC/baseline run) | ppo (an RL oracle)
  // Whether the policy's memory is wiped at every episode start of a run. Left out: the policy's
  // own rule: a CEC run keeps its memory for the whole run, a PPO policy resets its GRU state at
  // every episode start (as it was trained), a baseline run (DT, AT, BC-RNN, BCQ, CQL) follows
  // its method's rule (docs/baselines.md). true / false: CEC and PPO do so (true for a CEC model
  // trained without cross-episodic attention; false carries a PPO agent's GRU state across
  // episodes); a baseline run refuses either (its rule is part of the method).
  std::optional<bool> reset_each_episode;
  std::string label;  // method name in tables; empty = the checkpoint path
  // The table column this evaluation belongs to (`cec report`, docs/evaluation.md), for example
  // "Goal Maze (obstructed)"; empty = the task's display name (task_display_name).
  std::string setting;
  // The training seed (replicate) the evaluated policy belongs to, >= 0: written to summary.json
  // as "training_seed", so that `cec report` averages one row's seeds with an interval over them
  // instead of refusing two summaries for one cell; -1: none (not written).
  int64_t training_seed = -1;
  // true: argmax actions for CEC, baselines and RL oracles alike (the release's evaluation, used by
  // every table); false: actions sampled from each policy, as the PPO agents acted while recording.
  bool greedy = true;
  // GMM policies with greedy: "low_noise" (robomimic's evaluation: a mode drawn from the mixture,
  // its mean plus 1e-4 noise; used by every table) or "mode" (the most likely mode's mean, as the
  // exported policy and cec-run-policy act).
  GmmEval gmm_eval = GmmEval::kLowNoise;
  // "maze": the maze task of `env`; "manip": Lift or Can from `manip` (no difficulty levels: the
  // sequencing must be "none"; robomimic's protocol is runs x test_episodes, plain success).
  Suite suite = Suite::kMaze;
  envs::maze::MazeEnvOptions env;
  envs::manip::ManipTaskOptions manip;
  EvaluatorOptions eval;
  // cec only. "newest": the run folder's newest checkpoint; "all": every checkpoint of the run
  // folder is evaluated (into <name>/step_<N>/) and the best by plain success is the result
  // (robomimic's "maximum over training checkpoints").
  CheckpointChoice checkpoints = CheckpointChoice::kNewest;
  // A video of run 0's first `video_episodes` episodes (.mp4 or .avi; empty = none), frames of
  // video_size pixels high (maze: map beside the first-person view; manip: the agentview camera).
  std::string video;
  int video_size = 256;
  int video_episodes = 3;
  double video_fps = 20;
  // TensorBoard scalars of the result (eval/success, eval/plain_success, eval/success_level_<k>)
  // beside summary.json, at the checkpoint's step (0 when the policy is not a step_<N>.pt file).
  bool tensorboard = true;
  // The teacher of a demonstration prompt (eval.prompt_episodes > 0; maze suite only): "explorer",
  // the exploring demonstrator (envs/maze/explorer.h), one per run, its memory fresh per run.
  std::string prompt_teacher;

  template <class V>
  void fields(V& v) {
    v("name", name);
    v("runs_dir", runs_dir);
    v("policy", policy);
    v("reset_each_episode", reset_each_episode);
    v("label", label);
    v("setting", setting);
    v("training_seed", training_seed);
    v("greedy", greedy);
    v("gmm_eval", gmm_eval);
    v("suite", suite);
    v("env", env);
    v("manip", manip);
    v("eval", eval);
    v("checkpoints", checkpoints);
    v("video", video);
    v("video_size", video_size);
    v("video_episodes", video_episodes);
    v("video_fps", video_fps);
    v("tensorboard", tensorboard);
    v("prompt_teacher", prompt_teacher);
  }
};

// Checks the suite-level keys (suite, checkpoints, video options, manip sequencing); errors name
// `where` and the key.
void validate(const EvalConfig& config, const std::string& where);

// The env of config.suite, built the same way for every run.
std::unique_ptr<envs::Env> make_eval_env(const EvalConfig& config, const std::string& where);

// Evaluates `policy` on the config's env and writes <out_dir>/episodes.csv and summary.json (and
// config.video when set; an events file when config.tensorboard). The test difficulty is
// eval.sequencing.test_difficulty, or the env's when that is < 0 (manip: none, 0). The paper's
// rule (summary "paper_rule", MethodResult::scored_by_window) is the policy's on the maze suite
// and plain success on manip (robomimic's protocol, for every policy). summary.json's "setting"
// is config.setting or the task's display name.
// record_store (empty: none): DAgger's data. Every episode the policy plays (its memory as the
// evaluation keeps it) is also written to this episode store, labelled with the actions the
// exploring demonstrator (envs/maze/explorer.h, one per run, its memory kept for the run) would
// have taken at each of the policy's states: episode i of the store is run i / K's episode i % K
// (K episodes per run), attributes world = run, world_episode, agreement (the fraction of steps at
// which the policy did what the demonstrator would have), stage_update = the store index. The
// store must be new or empty (a recording writes it whole); maze suite (every observation field
// the policy sees is recorded), not in a distributed job.
MethodResult run_evaluation(const EvalConfig& config, EvalPolicy& policy, const std::string& source,
                            const std::string& out_dir, const std::string& record_store = "");

// robomimic's rule over a run's checkpoints: the index of the best result by plain success mean
// (the first of equals, so the earliest checkpoint wins a tie). results must not be empty.
size_t best_checkpoint(const std::vector<MethodResult>& results);

}  // namespace cec::eval
