// One trainable baseline (DT, AT, BC-RNN, BCQ, CQL): its networks and optimisers, one update per
// training step on a batch it draws from the training trajectories, the checkpoint contents, and
// the policy the evaluator drives. The generic loop (cec/baselines/baseline_trainer) owns steps,
// metrics.csv, checkpoints and resume; an Algorithm owns everything that defines the method.
#pragma once
#include <torch/torch.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cec/core/rng.h"
#include "cec/baselines/trajectory.h"
#include "cec/eval/eval_policy.h"

namespace cec::baselines {

// How the evaluator's policy acts. greedy: the method's evaluation action (DT/AT argmax, BC-RNN
// low-noise GMM, BCQ best of N proposals, CQL tanh(mean)); false: a full sample where the method
// has one. Per-run randomness comes from eval::run_rngs (the evaluation's one rule, shared with
// CEC), so a run's actions do not depend on the batching of runs.
struct EvalSettings {
  bool greedy = true;
  uint64_t seed = 0;
  std::string label;  // EvalPolicy::name()
  // GMM policies (BC-RNN) with greedy: the mean of the most likely mode instead of robomimic's
  // low-noise sample (the eval config's gmm_eval: mode, a diagnostic; the tables use low_noise).
  bool gmm_mode = false;
};

// A discrete-action evaluation policy that keeps its last act()'s logits [R, n_actions] (DT, AT):
// `cec export` compares an export's logits with them (first_step_check, baseline_export.h).
class LogitsPolicy {
 public:
  virtual ~LogitsPolicy() = default;
  virtual const torch::Tensor& last_logits() const = 0;
};

class Algorithm {
 public:
  virtual ~Algorithm() = default;
  virtual std::string method() const = 0;  // its name in the method registry (kDtMethod, ...)

  // Called once before the first update with the whole training set (and again after a resume):
  // statistics the method keeps from its data (e.g. DT's evaluation target return) are taken here
  // and saved with the checkpoint.
  virtual void prepare(const std::vector<Trajectory>& data) { (void)data; }

  // One training step: draws the batch from `data` with `rng` only (so a step is a pure function of
  // the parameters, the data and rng), updates every network of the method once, and returns named
  // scalars for metrics.csv ("loss" always, the method's other terms beside it). A non-finite loss
  // throws cec::Error before any parameter changes.
  virtual std::map<std::string, double> update(const std::vector<Trajectory>& data, core::Rng& rng) = 0;

  // Every network, optimiser and kept statistic, under stable names; load() fails (cec::Error
  // naming the entry) when the archive does not match the configured networks.
  virtual void save(torch::serialize::OutputArchive& archive) const = 0;
  virtual void load(torch::serialize::InputArchive& archive) = 0;

  // The trained policy for the evaluator (does not need the training data).
  virtual std::unique_ptr<eval::EvalPolicy> make_eval_policy(const EvalSettings& settings) const = 0;

  // Training samples one update consumes (transitions, window steps or trajectory steps), for the
  // samples/s the trainer and `cec bench baselines` report.
  virtual int64_t samples_per_update(const std::vector<Trajectory>& data) const = 0;
};

// A generator for LibTorch's samplers (torch::randn(..., gen)) seeded from rng: the method's
// randomness stays on the step's own generator, never on the process-wide one.
at::Generator torch_generator(core::Rng& rng);

}  // namespace cec::baselines
