// The evaluator (paper §3.3): R independent runs, each a chain of test episodes with the policy's
// memory carried across episodes and levels; runs are batched through the policy in parallel.
#pragma once
#include <cstdint>
#include <functional>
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

  template <class V>
  void fields(V& v) {
    v("runs", runs);
    v("batch", batch);
    v("threads", threads);
    v("seed", seed);
    v("sequencing", sequencing);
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

// make_env(run) builds the env of a run. Episode k of run r is reset with seed
// mix_seed(mix_seed(seed, r), k) and the sequencer's difficulty, so results depend on
// (seed, r, k) only, never on the batch size or thread count.
EvalResult evaluate(const std::function<std::unique_ptr<envs::Env>(int run)>& make_env, EvalPolicy& policy,
                    const EvaluatorOptions& options, double test_difficulty);

// Per-episode CSV: run,level,difficulty,episode,test,return,success,length (written atomically).
void write_episode_csv(const EvalResult& result, const std::string& path);

}  // namespace cec::eval
