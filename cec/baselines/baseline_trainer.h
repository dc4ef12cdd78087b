// The baselines' trainer: steps of Algorithm::update on in-memory trajectories through the one
// training loop (cec/train/training_loop.h, CEC's too), metrics.csv with the method's own columns,
// atomic checkpoints and exact resume. Step s draws its
// batch from core::Rng(mix_seed(mix_seed(seed, 0xba5e), s)), so the batches are a pure function of
// (seed, s): a resumed run sees exactly the batches of an uninterrupted one.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cec/baselines/algorithm.h"
#include "cec/train/checkpoint.h"
#include "cec/train/training_loop.h"

namespace cec::baselines {

struct BaselineTrainOptions {
  int64_t steps = 1000;            // updates of the run (one batch each)
  int64_t seed = 0;                // parameter initialisation and the batch draws
  int64_t log_every = 50;          // metrics.csv row every this many steps (and at the end)
  int64_t checkpoint_every = 1000;  // checkpoint every this many steps (and at the end)
  int64_t keep_checkpoints = 0;    // keep only the newest N checkpoints; 0 keeps all
  bool tensorboard = true;         // train/<metrics.csv column> scalars in an events file beside metrics.csv

  template <class V>
  void fields(V& v) {
    v("steps", steps);
    v("seed", seed);
    v("log_every", log_every);
    v("checkpoint_every", checkpoint_every);
    v("keep_checkpoints", keep_checkpoints);
    v("tensorboard", tensorboard);
  }
};
void validate(const BaselineTrainOptions& o, const std::string& where);

// A baseline checkpoint: format tag, method, step, wall time and the algorithm's archive.
struct BaselineCheckpoint {
  int64_t step = 0;
  double elapsed_s = 0;
  std::string method;
};
void save_baseline_checkpoint(const std::string& path, const Algorithm& algorithm, const BaselineCheckpoint& meta);
// Restores `algorithm` in place; fails naming the file when it is not a baseline checkpoint of
// algorithm.method() or its contents do not match the configured networks.
BaselineCheckpoint load_baseline_checkpoint(const std::string& path, Algorithm& algorithm);
// A baseline checkpoint's identity without its config (`cec checkpoint info`): its step, method,
// and every tensor the method saved (parameters and buffers of all its networks, in name order),
// with their FNV-1a 64 checksum; equal for bitwise-equal contents. From the file's verified bytes
// (train::read_checkpoint_bytes, read once by the caller; `path` names the file in errors);
// nullopt when they carry another format tag (a CEC checkpoint: train::digest_checkpoint_bytes).
struct BaselineDigest {
  std::string method;
  train::CheckpointDigest digest;
};
std::optional<BaselineDigest> digest_baseline_archive(const std::string& bytes, const std::string& path);

class BaselineTrainer : public train::TrainingLoop {
 public:
  // run_dir receives metrics.csv and checkpoints/ (step_<N>.pt, the CEC trainer's naming).
  BaselineTrainer(Algorithm& algorithm, BaselineTrainOptions options, std::string run_dir);

  // Restores the newest checkpoint of run_dir/checkpoints; false (nothing changed) when none.
  bool resume();
  // Trains until options.steps updates are done. after_step (optional) sees each step's scalars.
  void run(const std::vector<Trajectory>& data,
           const std::function<void(int64_t step, const std::map<std::string, double>&)>& after_step = {});

  // The generator of step s (0-based) for `seed`.
  static core::Rng step_rng(int64_t seed, int64_t step);

 private:
  // The one loop's hooks (cec/train/training_loop.h).
  double loop_step() override;
  std::string loop_header() override;
  void loop_row(train::MetricsLog& log, double per_s, double elapsed_s) override;
  void loop_save(const std::string& path) override;
  std::string loop_progress() const override;
  void loop_after_step() override;

  Algorithm& algorithm_;
  BaselineTrainOptions options_;
  // The loop's state during run(): the data, the samples of one update, the step's scalars, the
  // metrics columns (the first row's scalar names) and the caller's after-step callback.
  const std::vector<Trajectory>* data_ = nullptr;
  double per_update_ = 0;
  std::map<std::string, double> stats_;
  std::vector<std::string> columns_;
  std::function<void(int64_t, const std::map<std::string, double>&)> after_step_;
};

}  // namespace cec::baselines
