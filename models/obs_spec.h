// The observation and action specs of a policy: which keys it reads, in which per-step shape and
// dtype, and what it emits. The exporter and evaluator enumerate them to feed the policy.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "cec/core/array_spec.h"

namespace cec::models {

// The observation keys a policy reads are core::ObsSpec (cec/core/array_spec.h), the type the envs
// emit and the stores describe.
struct ActionSpec {
  bool discrete = true;
  int64_t n_actions = 0;   // discrete: actions are int64 in [0, n_actions)
  int64_t action_dim = 0;  // continuous: actions are float32 [action_dim] in [-1, 1]
};

}  // namespace cec::models
