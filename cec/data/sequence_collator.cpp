// Collating curricular sequences into a Batch.
#include "cec/data/sequence_collator.h"

#include <algorithm>

#include "cec/core/error.h"
#include "cec/core/torch_dtype.h"

namespace cec::data {

namespace {

std::vector<int64_t> step_shape(const torch::Tensor& t) {
  auto s = t.sizes().vec();
  s.erase(s.begin());
  return s;
}

std::string type_str(const torch::Tensor& t) {
  return core::dtype_name(t.scalar_type()) + " " + core::shape_str(step_shape(t));
}

}  // namespace

Batch collate_sequences(const std::vector<SequenceSteps>& sequences, int64_t chunk_len, int64_t max_chunks) {
  check(chunk_len > 0, "collate_sequences: chunk_len must be positive");
  check(!sequences.empty(), "collate_sequences: no sequences");
  const int64_t B = static_cast<int64_t>(sequences.size());
  const EpisodeSteps* ref = nullptr;
  std::vector<int64_t> len(B, 0);
  for (int64_t b = 0; b < B; ++b) {
    check(!sequences[b].episodes.empty(), "collate_sequences: a sequence without episodes");
    if (!ref) ref = sequences[b].episodes.front().get();
    for (const auto& e : sequences[b].episodes) {
      len[b] += e->length;
      // Every episode must match the first one's keys and per-step types to share batch tensors.
      auto mismatch = [&](const std::string& key, const std::string& expected, const std::string& found) {
        fail_input(sequences[b].source, key, expected + " (as in the batch's first episode)", found);
      };
      if (e->obs.size() != ref->obs.size()) mismatch("observation keys", std::to_string(ref->obs.size()) + " keys",
                                                     std::to_string(e->obs.size()) + " keys");
      for (const auto& [k, t] : ref->obs) {
        auto it = e->obs.find(k);
        if (it == e->obs.end()) mismatch("obs/" + k, "the key", "missing");
        if (it->second.scalar_type() != t.scalar_type() || step_shape(it->second) != step_shape(t))
          mismatch("obs/" + k, type_str(t), type_str(it->second));
      }
      if (e->actions.scalar_type() != ref->actions.scalar_type() ||
          step_shape(e->actions) != step_shape(ref->actions))
        mismatch("actions", type_str(ref->actions), type_str(e->actions));
    }
  }
  int64_t K = 0;
  std::vector<int64_t> used(B);
  for (int64_t b = 0; b < B; ++b) {
    int64_t k = (len[b] + chunk_len - 1) / chunk_len;
    if (max_chunks > 0) k = std::min(k, max_chunks);
    used[b] = std::min(len[b], k * chunk_len);
    K = std::max(K, k);
  }
  const int64_t S = K * chunk_len;

  auto batch_like = [&](const torch::Tensor& per_episode) {
    std::vector<int64_t> shape{B, S};
    const auto s = step_shape(per_episode);
    shape.insert(shape.end(), s.begin(), s.end());
    return torch::zeros(shape, per_episode.options());
  };
  Batch batch;
  batch.chunk_len = chunk_len;
  for (const auto& [k, t] : ref->obs) batch.obs[k] = batch_like(t);
  batch.actions = batch_like(ref->actions);
  batch.prev_actions = batch_like(ref->actions);
  const bool discrete = !ref->actions.is_floating_point();
  batch.first = torch::zeros({B, S}, torch::kBool);
  batch.mask = torch::zeros({B, S}, torch::kBool);
  batch.episode = torch::full({B, S}, -1, torch::kInt64);

  for (int64_t b = 0; b < B; ++b) {
    const auto& seq = sequences[b];
    batch.sources.push_back(seq.source);
    int64_t t0 = 0;
    for (size_t i = 0; i < seq.episodes.size() && t0 < used[b]; ++i) {
      const EpisodeSteps& e = *seq.episodes[i];
      const int64_t n = std::min(e.length, used[b] - t0);
      for (const auto& [k, t] : e.obs) batch.obs[k][b].narrow(0, t0, n).copy_(t.narrow(0, 0, n));
      batch.actions[b].narrow(0, t0, n).copy_(e.actions.narrow(0, 0, n));
      batch.episode[b].narrow(0, t0, n).fill_(static_cast<int64_t>(i));
      t0 += n;
    }
    batch.mask[b].narrow(0, 0, used[b]).fill_(true);
    batch.first[b][0] = true;
    // The previous action runs over the whole sequence; only its first step has none.
    if (used[b] > 1) batch.prev_actions[b].narrow(0, 1, used[b] - 1).copy_(batch.actions[b].narrow(0, 0, used[b] - 1));
    if (discrete) batch.prev_actions[b][0].fill_(-1);
  }
  return batch;
}

}  // namespace cec::data
