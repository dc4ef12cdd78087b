// The contract between the sequence loader and the trainer: a batch of curricular sequences,
// already padded to a whole number of chunks. Time runs over K chunks of `chunk_len` steps
// (S = K * chunk_len); the trainer feeds chunk k = steps [k*chunk_len, (k+1)*chunk_len) with the
// memory carried from chunk k-1.
#pragma once
#include <torch/torch.h>

#include <map>
#include <string>
#include <vector>

namespace cec::data {

struct Batch {
  // Observation key -> [B, S, ...] in its stored dtype (images uint8 CHW, low-dim float32).
  std::map<std::string, torch::Tensor> obs;
  torch::Tensor actions;       // [B, S] int64 (discrete) or [B, S, A] float32 (continuous)
  torch::Tensor prev_actions;  // like actions: the action of the previous step of the sequence,
                               // across episode and chunk boundaries. At the start of a sequence:
                               // -1 for discrete actions ("no previous action", its own embedding
                               // row), zeros for continuous ones.
  torch::Tensor first;         // [B, S] bool: true at the first step of a sequence (wipes memory)
  torch::Tensor mask;          // [B, S] bool: true on real steps, false on padding
  torch::Tensor episode;       // [B, S] int64: index of the episode within its sequence (-1 on padding)
  int64_t chunk_len = 0;
  // One human-readable description per sequence (files and episodes it was drawn from), named in
  // errors such as a non-finite loss.
  std::vector<std::string> sources;

  int64_t batch_size() const { return mask.size(0); }
  int64_t steps() const { return mask.size(1); }
  int64_t num_chunks() const { return chunk_len > 0 ? steps() / chunk_len : 0; }
};

// Sequences [begin, end) of `batch` (views of its tensors, the same chunk layout): one rank's share
// of a batch in data-parallel training.
Batch slice_rows(const Batch& batch, int64_t begin, int64_t end);

// Where the trainer gets batches: the prefetching loader, or synthetic sources in tests. The
// state is an opaque string saved in checkpoints so that a resumed run sees the same batches.
class BatchSource {
 public:
  virtual ~BatchSource() = default;
  virtual Batch next() = 0;
  virtual std::string state() const = 0;
  virtual void set_state(const std::string& state) = 0;
};

}  // namespace cec::data
