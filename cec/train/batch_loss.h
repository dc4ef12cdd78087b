// The imitation loss of one batch of curricular sequences: the chunks are fed in order with the
// policy memory carried from chunk to chunk, and the masked NLL is averaged over all valid steps.
#pragma once
#include <torch/torch.h>

#include <functional>
#include <limits>
#include <vector>

#include <utility>

#include "cec/core/rng.h"
#include "cec/data/batch.h"
#include "models/cec_policy.h"

namespace cec::train {

// The ablation "w/o cross-episodic attention": returns (first_bs, prev_actions) where every
// episode start inside a sequence (a change of batch.episode onto a real step) is also a `first`
// step and its previous action is reset to "none" (-1 discrete, zeros continuous), so nothing of an
// earlier episode reaches the policy.
std::pair<torch::Tensor, torch::Tensor> isolate_episodes(const data::Batch& batch);

// "[0] src; [1] src; ...": the batch's sources, for error messages.
std::string sources_text(const data::Batch& batch);

// Fails (cec::Error naming the batch's sources) unless every field has the shapes of the Batch
// contract and the steps are a whole number of chunks.
void check_batch(const data::Batch& batch);

struct BatchLoss {
  torch::Tensor loss;       // scalar: -sum over valid steps of log pi(a_t) / valid_steps
  int64_t valid_steps = 0;  // steps with mask true
};

// The NLL summed per episode index of a sequence (Batch::episode: 0 = a sequence's first
// episode): nll[e] over the valid steps of episode e, steps[e] their count. Accumulates.
struct EpisodeNll {
  std::vector<double> nll, steps;
  void add(int64_t episode, double nll_sum, double n);
  // Mean NLL per valid step of episode e; NaN where it has none.
  double mean(size_t e) const;
};

// Differentiable loss of `batch` (one forward per chunk; no backward). cross_episodic = false
// applies isolate_episodes first. Tensors are moved to `device` one chunk at a time. rng feeds the
// policy's random augmentations. by_episode (optional) also accumulates the NLL per episode index
// (detached; what the trainer's validation writes to val_loss_by_episode.csv).
BatchLoss batch_loss(models::CecPolicyImpl& policy, const data::Batch& batch, bool cross_episodic,
                     torch::Device device, core::Rng* rng, EpisodeNll* by_episode = nullptr);

// The held-out loss of batches 0 .. count-1 of `batch` (the trainer's validation, `cec checkpoint
// loss`): without autograd, the policy in eval mode (its mode restored after), no augmentation.
struct HeldOutLoss {
  double nll = std::numeric_limits<double>::quiet_NaN();  // mean NLL per valid step; NaN if none
  int64_t valid_steps = 0;
  EpisodeNll by_episode;
};
HeldOutLoss held_out_loss(models::CecPolicyImpl& policy, int64_t count, const std::function<data::Batch(int64_t)>& batch,
                          bool cross_episodic, torch::Device device);

}  // namespace cec::train
