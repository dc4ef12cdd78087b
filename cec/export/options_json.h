// JSON text of the policy options and specs stored in an exported policy: the options struct is
// walked through its fields() visitor, so every hyperparameter is recorded without a YAML library
// (JSON is also valid YAML flow syntax, so the text pastes into a `policy:` block).
#pragma once
#include <string>
#include <vector>

#include "models/cec_policy.h"

namespace cec::exporting {

// {"observations": [...], "encoder": "impala", ...}: every field of CecPolicyOptions, nested.
std::string options_json(const models::CecPolicyOptions& options);
// [{"key": "rgb", "shape": [3, 72, 96], "dtype": "uint8"}, ...] in the policy's spec order.
std::string observation_spec_json(const std::vector<models::ObsKeySpec>& spec);
// {"discrete": true, "n_actions": 7} or {"discrete": false, "action_dim": 7, "low": -1, "high": 1}.
std::string action_spec_json(const models::ActionSpec& spec);

}  // namespace cec::exporting
