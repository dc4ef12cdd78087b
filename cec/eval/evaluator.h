// The evaluator (paper §3.3): R independent runs, each a chain of test episodes with the policy's
// memory carried across episodes and levels; runs are batched through the policy in parallel.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cec/eval/eval_policy.h"
#include "cec/eval/metrics.h"
#include "cec/eval/sequencing.h"
#include "envs/env.h"

namespace cec::eval {

struct EvaluatorOptions {
  int runs = 20;        // independent runs (paper: 20)
  int batch = 20;       // runs stepped together through the policy (1 = one at a time)
  int threads = 1;      // env-stepping threads
  uint64_t seed = 12345;
  SequencingOptions sequencing;
  // A demonstration prompt: the first prompt_episodes episodes of every run are played by a
  // teacher (evaluate()'s `teacher`: its actions are executed, the policy still acts and its memory
  // sees them, EvalPolicy::executed gets the teacher's actions), at the test level and not scored;
  // then test_episodes episodes are played by the policy. 0: none.
  int prompt_episodes = 0;
  // Sharded evaluation (set by run_evaluation in a distributed job, not a config key): only runs
  // [run_begin, run_end) are played; run_end 0 = all. Run r is the same whichever process plays it.
  int run_begin = 0, run_end = 0;

  template <class V>
  void fields(V& v) {
    v("runs", runs);
    v("batch", batch);
    v("threads", threads);
    v("seed", seed);
    v("sequencing", sequencing);
    v("prompt_episodes", prompt_episodes);
  }
  void validate(const std::string& where) const;
};

struct EpisodeRecord {
  int run = 0;
  int level = 0;          // sequencing level (lower levels first, the test level last)
  double difficulty = 0;  // the env's difficulty knob for the episode
  int episode = 0;        // index within the run
  bool test = false;      // scored (played at the test level)
  double ret = 0;
  bool success = false;
  int64_t length = 0;
};

struct EvalResult {
  std::vector<EpisodeRecord> episodes;  // in (run, episode) order
  std::vector<double> run_scores;       // max sliding-window success rate of each run
  MeanStd score;                        // over runs, as a fraction in [0, 1]
  std::vector<double> run_plain;        // plain success rate of each run's test episodes
  MeanStd plain;                        // over runs, as a fraction in [0, 1]
  int64_t steps = 0;                    // policy steps taken
  double seconds = 0;
};

// Sees the env of a run whenever it shows a new state of the run's episode `episode`: after each
// reset, after each step, and at the end of each episode before the next reset (e.g. to record a
// video of run 0). May be called from an env-stepping thread, never twice at once for one run.
using EnvObserver = std::function<void(int run, int64_t episode, envs::Env& env)>;

// The teacher of a demonstration prompt: the action for run `run` in the state `env` shows (called
// from the evaluating thread, once per step of a prompt episode, in step order for each run).
using Teacher = std::function<int64_t(int run, envs::Env& env)>;

// One episode of a labelled recording (DAgger's data, Ross et al. 2011): at every state of the
// episode, what the policy saw, what the env executed (the policy's action, or a prompt teacher's)
// and what a labeller (the demonstrator) would have done there.
struct LabelledEpisode {
  int run = 0;
  int64_t episode = 0;    // index within the run
  uint64_t seed = 0;      // its EpisodeConfig seed
  double difficulty = 0;
  std::map<std::string, std::vector<torch::Tensor>> obs;  // field -> the T observations, each [...]
  std::vector<int64_t> labels, executed;                   // [T] each
  std::vector<float> rewards;                              // [T] raw task rewards
  bool success = false;
  double ret = 0;  // raw return
};

// What evaluate() records when `labeller` is set (discrete-action envs only): the labeller is
// asked for every state of every episode of every run, before the step (so a demonstrator with
// memory sees the whole run, whoever acts), and each batch of runs' finished episodes go to
// `sink` in (run, episode) order once the batch is done. Recording changes no action.
struct Recording {
  Teacher labeller;
  std::function<void(LabelledEpisode&& episode)> sink;
};

// make_env(run) builds the env of a run. The runs of a batch step through one envs::VectorEnv
// whose seed rule resets episode k of run r with mix_seed(mix_seed(seed, r), k), at the
// sequencer's difficulty, so results depend on (seed, r, k) only, never on the batch size or
// thread count. The policy's actions are checked against the env's action spec.
// With options.prompt_episodes > 0 a teacher is required (cec::InputError otherwise); prompt
// episodes are recorded with test = false and sequencing starts after them.
EvalResult evaluate(const std::function<std::unique_ptr<envs::Env>(int run)>& make_env, EvalPolicy& policy,
                    const EvaluatorOptions& options, double test_difficulty, const EnvObserver& observer = {},
                    const Teacher& teacher = {}, const Recording& recording = {});

// The result of `runs` runs from their episode records (any order; sorted into (run, episode)
// order): scores, plain success and their mean and std over runs. steps and seconds are left 0.
EvalResult score_runs(std::vector<EpisodeRecord> episodes, int runs);

// The records of a result as text (one line per episode, exact doubles) and back, for gathering
// the shards of an evaluation; parse fails naming `where` on a malformed line.
std::string serialise_episodes(const EvalResult& result);
std::vector<EpisodeRecord> parse_episodes(const std::string& text, const std::string& where);

// Throws cec::InputError (where "policy <name>", key "actions") unless actions_r is [runs] integer
// for a discrete spec or [runs, dim] floating for a continuous one.
void check_policy_actions(const torch::Tensor& actions_r, const envs::ActionSpec& spec, int64_t runs,
                          const std::string& policy);

// Per-episode CSV: run,level,difficulty,episode,test,return,success,length (written atomically).
void write_episode_csv(const EvalResult& result, const std::string& path);

}  // namespace cec::eval
