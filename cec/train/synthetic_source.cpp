// Synthetic curricular sequences for tests, smoke runs and trainer benchmarks.
#include "cec/train/synthetic_source.h"

#include <torch/torch.h>

#include <cmath>
#include <sstream>

#include "cec/core/error.h"

namespace cec::train {

void validate(const SyntheticSourceOptions& o, const std::string& where) {
  auto need = [&](bool ok, const std::string& key, const std::string& expected, int64_t found) {
    if (!ok) fail_input(where, "synthetic." + key, expected, std::to_string(found));
  };
  need(o.batch_size > 0, "batch_size", "an integer > 0", o.batch_size);
  need(o.chunk_len > 0, "chunk_len", "an integer > 0", o.chunk_len);
  need(o.num_chunks > 0, "num_chunks", "an integer > 0", o.num_chunks);
  need(o.levels > 0, "levels", "an integer > 0", o.levels);
  need(o.episodes_min > 0, "episodes_min", "an integer > 0", o.episodes_min);
  need(o.episodes_max >= o.episodes_min, "episodes_max", "an integer >= episodes_min", o.episodes_max);
  need(o.episode_len_min > 0, "episode_len_min", "an integer > 0", o.episode_len_min);
  need(o.episode_len_max >= o.episode_len_min, "episode_len_max", "an integer >= episode_len_min",
       o.episode_len_max);
  need(o.obs_dim >= 2, "obs_dim", "an integer >= 2 (episode-start and hit markers)", o.obs_dim);
  need(o.action_dim >= 0, "action_dim", "an integer >= 0", o.action_dim);
  need(o.action_dim > 0 || o.num_actions >= 2, "num_actions", "an integer >= 2 (or action_dim > 0)",
       o.num_actions);
  if (o.obs_key.empty()) fail_input(where, "synthetic.obs_key", "a non-empty name", "''");
  if (!o.image_key.empty()) {
    need(o.image_channels > 0, "image_channels", "an integer > 0", o.image_channels);
    need(o.image_height > 0, "image_height", "an integer > 0", o.image_height);
    need(o.image_width > 0, "image_width", "an integer > 0", o.image_width);
  }
}

SyntheticSource::SyntheticSource(SyntheticSourceOptions options)
    : o_(std::move(options)), rng_(core::mix_seed(static_cast<uint64_t>(o_.seed), 0x5e9)) {
  validate(o_, "synthetic source");
}

data::Batch SyntheticSource::next() {
  const int64_t B = o_.batch_size, S = o_.chunk_len * o_.num_chunks, D = o_.obs_dim;
  const bool continuous = o_.action_dim > 0;
  const int64_t A = continuous ? o_.action_dim : 1;

  std::vector<float> obs(B * S * D, 0.0f), act_f(B * S * A, 0.0f), prev_f(B * S * A, 0.0f);
  std::vector<int64_t> act_i(B * S, 0), prev_i(B * S, 0), episode(B * S, -1);
  std::vector<uint8_t> mask(B * S, 0), first(B * S, 0);
  std::vector<float> image_base(B * S, 0.0f);
  data::Batch batch;

  for (int64_t b = 0; b < B; ++b) {
    const int64_t seq_id = drawn_++;
    const int64_t goal = continuous ? 0 : rng_.uniform_int(0, o_.num_actions - 1);
    std::vector<float> goal_vec(A);
    for (auto& g : goal_vec) g = static_cast<float>(rng_.uniform() * 1.6 - 0.8);
    int64_t t = 0, ep = 0;
    for (int64_t level = 0; level < o_.levels && t < S; ++level) {
      const double skill = static_cast<double>(level + 1) / static_cast<double>(o_.levels);
      const int64_t count = rng_.uniform_int(o_.episodes_min, o_.episodes_max);
      for (int64_t e = 0; e < count && t < S; ++e, ++ep) {
        const int64_t len = rng_.uniform_int(o_.episode_len_min, o_.episode_len_max);
        for (int64_t k = 0; k < len && t < S; ++k, ++t) {
          const int64_t i = b * S + t;
          mask[i] = 1;
          episode[i] = ep;
          float* x = &obs[i * D];
          for (int64_t d = 0; d < D; ++d) x[d] = static_cast<float>(rng_.normal(0.0, 0.1));
          x[0] += k == 0 ? 1.0f : 0.0f;
          image_base[i] = static_cast<float>(rng_.uniform_int(0, 255));
          if (continuous) {
            float err = 0.0f;
            for (int64_t a = 0; a < A; ++a) {
              const double v = goal_vec[a] + rng_.normal(0.0, 0.5 * (1.0 - skill) + 0.05);
              act_f[i * A + a] = static_cast<float>(std::max(-1.0, std::min(1.0, v)));
              if (t > 0) err += std::abs(act_f[(i - 1) * A + a] - goal_vec[a]);
            }
            x[1] += t > 0 ? -err : 0.0f;
          } else {
            const bool hit = rng_.bernoulli(skill);
            act_i[i] = hit ? goal : rng_.uniform_int(0, o_.num_actions - 1);
            x[1] += (t > 0 && act_i[i - 1] == goal) ? 1.0f : 0.0f;
          }
        }
      }
    }
    // The previous action runs across episode boundaries; the sequence start has none.
    for (int64_t s = 0; s < S; ++s) {
      const int64_t i = b * S + s;
      if (continuous) {
        for (int64_t a = 0; a < A; ++a) prev_f[i * A + a] = s > 0 && mask[i] ? act_f[(i - 1) * A + a] : 0.0f;
      } else {
        prev_i[i] = s == 0 ? -1 : (mask[i] ? act_i[i - 1] : 0);
      }
    }
    first[b * S] = 1;
    std::ostringstream src;
    src << "synthetic seed " << o_.seed << " sequence " << seq_id << " (" << ep << " episodes, " << t << " steps)";
    batch.sources.push_back(src.str());
  }

  auto u8 = torch::TensorOptions().dtype(torch::kUInt8);
  batch.obs[o_.obs_key] = torch::from_blob(obs.data(), {B, S, D}, torch::kFloat32).clone();
  if (!o_.image_key.empty()) {
    const int64_t pixels = o_.image_channels * o_.image_height * o_.image_width;
    auto pattern = torch::arange(pixels, torch::kFloat32).mul_(7.0).remainder_(256.0);
    auto base = torch::from_blob(image_base.data(), {B, S, 1}, torch::kFloat32);
    batch.obs[o_.image_key] = (base + pattern.view({1, 1, pixels}))
                                  .remainder_(256.0)
                                  .to(torch::kUInt8)
                                  .view({B, S, o_.image_channels, o_.image_height, o_.image_width});
  }
  if (continuous) {
    batch.actions = torch::from_blob(act_f.data(), {B, S, A}, torch::kFloat32).clone();
    batch.prev_actions = torch::from_blob(prev_f.data(), {B, S, A}, torch::kFloat32).clone();
  } else {
    batch.actions = torch::from_blob(act_i.data(), {B, S}, torch::kInt64).clone();
    batch.prev_actions = torch::from_blob(prev_i.data(), {B, S}, torch::kInt64).clone();
  }
  batch.first = torch::from_blob(first.data(), {B, S}, u8).to(torch::kBool);
  batch.mask = torch::from_blob(mask.data(), {B, S}, u8).to(torch::kBool);
  batch.episode = torch::from_blob(episode.data(), {B, S}, torch::kInt64).clone();
  batch.chunk_len = o_.chunk_len;
  if (o_.row_end > 0) return data::slice_rows(batch, o_.row_begin, o_.row_end);
  return batch;
}

std::string SyntheticSource::state() const { return std::to_string(drawn_) + "\n" + rng_.state(); }

void SyntheticSource::set_state(const std::string& state) {
  const auto nl = state.find('\n');
  check(nl != std::string::npos, "synthetic source: malformed state (no sequence counter)");
  try {
    drawn_ = std::stoll(state.substr(0, nl));
  } catch (const std::exception&) {
    throw Error("synthetic source: malformed state (bad sequence counter)");
  }
  rng_.set_state(state.substr(nl + 1));
}

}  // namespace cec::train
