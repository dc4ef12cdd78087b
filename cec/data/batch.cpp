// Row slices of batches.
#include "cec/data/batch.h"

#include "cec/core/error.h"

namespace cec::data {

Batch slice_rows(const Batch& batch, int64_t begin, int64_t end) {
  check(0 <= begin && begin < end && end <= batch.batch_size(),
        "slice_rows: rows [" + std::to_string(begin) + ", " + std::to_string(end) + ") of a batch of " +
            std::to_string(batch.batch_size()));
  Batch out;
  for (const auto& [key, t] : batch.obs) out.obs[key] = t.slice(0, begin, end);
  out.actions = batch.actions.slice(0, begin, end);
  out.prev_actions = batch.prev_actions.slice(0, begin, end);
  out.first = batch.first.slice(0, begin, end);
  out.mask = batch.mask.slice(0, begin, end);
  out.episode = batch.episode.slice(0, begin, end);
  out.chunk_len = batch.chunk_len;
  for (int64_t b = begin; b < end && b < static_cast<int64_t>(batch.sources.size()); ++b)
    out.sources.push_back(batch.sources[static_cast<size_t>(b)]);
  return out;
}

}  // namespace cec::data
