// Shared pieces of the trainer tests: a tiny CEC policy over the synthetic source's observation,
// fresh scratch folders, and parameter comparison.
#pragma once
#include <torch/torch.h>

#include <filesystem>
#include <string>

#include "cec/core/fs.h"
#include "cec/train/synthetic_source.h"
#include "models/cec_policy.h"
#include "scratch.h"
#include "test_paths.h"

namespace train_test {

// Tiny model: 2 layers of width 16, chunks of `context` steps attending to `max_len` keys.
inline cec::models::CecPolicyOptions tiny_policy(int64_t context = 8, int64_t max_len = 8, bool continuous = false) {
  cec::models::CecPolicyOptions o;
  o.observations({{"state", {4}, cec::core::DType::kFloat32}});
  o.txl().hidden(16).layers(2).heads(2).context_len(context).memory_size(context + max_len);
  if (continuous) {
    o.use_prev_action(false);
    o.head(cec::models::HeadKind::kGmm);
    o.gmm().action_dim(2).modes(3).hidden(16);
  } else {
    o.categorical().n_actions(4).hidden(16);
    o.prev_action().dim(4);
  }
  return o;
}

inline cec::train::SyntheticSourceOptions tiny_source(int64_t seed = 0) {
  cec::train::SyntheticSourceOptions o;
  o.batch_size = 2;
  o.chunk_len = 8;
  o.num_chunks = 3;
  o.seed = seed;
  return o;
}

inline std::string fresh_dir(const std::string& name) { return cec::test::fresh_dir("test_tmp/train", name); }

inline bool same_parameters(const torch::nn::Module& a, const torch::nn::Module& b) {
  const auto pa = a.named_parameters(), pb = b.named_parameters();
  if (pa.size() != pb.size()) return false;
  for (const auto& p : pa)
    if (!pb.contains(p.key()) || !torch::equal(p.value(), pb[p.key()])) return false;
  return true;
}

}  // namespace train_test
