// Synthetic curricular sequences: a BatchSource that needs no dataset, for tests, smoke runs and
// trainer benchmarks. Each sequence hides a goal; episodes of later levels act on it more often.
#pragma once
#include <cstdint>
#include <string>

#include "cec/core/rng.h"
#include "cec/data/batch.h"

namespace cec::train {

struct SyntheticSourceOptions {
  int64_t batch_size = 2;
  int64_t chunk_len = 8;
  int64_t num_chunks = 3;  // sequences are padded (or cut) to num_chunks * chunk_len steps
  int64_t levels = 3;
  int64_t episodes_min = 1;  // episodes per level, drawn uniformly (the paper's C)
  int64_t episodes_max = 2;
  int64_t episode_len_min = 3;
  int64_t episode_len_max = 6;
  std::string obs_key = "state";  // low-dim observation [B, S, obs_dim] float32
  int64_t obs_dim = 4;
  std::string image_key;  // optional uint8 image observation [B, S, C, H, W]; empty = none
  int64_t image_channels = 3;
  int64_t image_height = 72;
  int64_t image_width = 96;
  int64_t num_actions = 4;  // discrete actions when action_dim == 0
  int64_t action_dim = 0;   // > 0: continuous actions in [-1, 1]^action_dim
  int64_t seed = 0;
  // Data-parallel training (set by the trainer, not a config key): next() returns sequences
  // [row_begin, row_end) of the batch of batch_size it draws; row_end 0 = all.
  int64_t row_begin = 0, row_end = 0;

  template <class V>
  void fields(V& v) {
    v("batch_size", batch_size);
    v("chunk_len", chunk_len);
    v("num_chunks", num_chunks);
    v("levels", levels);
    v("episodes_min", episodes_min);
    v("episodes_max", episodes_max);
    v("episode_len_min", episode_len_min);
    v("episode_len_max", episode_len_max);
    v("obs_key", obs_key);
    v("obs_dim", obs_dim);
    v("image_key", image_key);
    v("image_channels", image_channels);
    v("image_height", image_height);
    v("image_width", image_width);
    v("num_actions", num_actions);
    v("action_dim", action_dim);
    v("seed", seed);
  }
};

// Fails naming `where` and the key on an impossible setting (empty ranges, no action space).
void validate(const SyntheticSourceOptions& o, const std::string& where);

// Level l of L takes the hidden goal action with probability (l + 1) / L (continuous: the goal
// vector plus noise shrinking with the level), so the policy can only predict well by reading
// earlier episodes of the same sequence. obs[0] marks episode starts; obs[1] says whether the
// previous action hit the goal (the only reward-like signal).
class SyntheticSource : public data::BatchSource {
 public:
  explicit SyntheticSource(SyntheticSourceOptions options);
  data::Batch next() override;
  std::string state() const override;
  void set_state(const std::string& state) override;
  int64_t sequences_drawn() const { return drawn_; }

 private:
  SyntheticSourceOptions o_;
  core::Rng rng_;
  int64_t drawn_ = 0;
};

}  // namespace cec::train
