// The evaluation's seed rule for a policy's own random draws.
#include "cec/eval/eval_policy.h"

namespace cec::eval {

std::vector<core::Rng> run_rngs(uint64_t seed, int64_t runs, int64_t first_run) {
  std::vector<core::Rng> rngs;
  rngs.reserve(static_cast<size_t>(runs));
  for (int64_t r = 0; r < runs; ++r)
    rngs.emplace_back(core::mix_seed(core::mix_seed(seed, 0x5a3e), static_cast<uint64_t>(first_run + r)));
  return rngs;
}

}  // namespace cec::eval
