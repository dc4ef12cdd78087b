// Concatenating a sequence's episodes and collating sequences into a Batch: chunks of the context
// length with zero padding, loss mask, `first` flags, previous actions across episode and chunk
// boundaries and the episode index of every step.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "cec/data/batch.h"
#include "cec/data/episode_steps.h"

namespace cec::data {

// One curricular sequence: its episodes in order (level by level) and a description for errors.
struct SequenceSteps {
  std::vector<std::shared_ptr<const EpisodeSteps>> episodes;
  std::string source;
};

// A sequence of T = sum of its episodes' lengths steps (terminal observations are not steps)
// takes K = ceil(T / chunk_len) chunks, at most max_chunks when max_chunks > 0 (later steps are
// cut). The batch has S = chunk_len * (largest K) steps; a sequence's steps past its own T are
// padding: zeros, mask false, episode -1. first is true only at step 0. prev_actions[t] is the
// action at t-1 within the sequence (so across episode and chunk boundaries) and, at t = 0, -1
// for discrete and zeros for continuous actions. All episodes must have the same observation keys
// and per-step types (InputError naming the sequence otherwise).
Batch collate_sequences(const std::vector<SequenceSteps>& sequences, int64_t chunk_len, int64_t max_chunks = 0);

}  // namespace cec::data
