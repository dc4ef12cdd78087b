// Options -> JSON through the fields() visitors of the options structs (options_json.h).
#include "cec/export/options_json.h"

namespace cec::exporting {

std::string options_json(const models::CecPolicyOptions& options) { return fields_json(options); }

std::string observation_spec_json(const std::vector<core::ObsSpec>& spec) { return fields_json(spec); }

std::string action_spec_json(const models::ActionSpec& spec) {
  core::JsonLine j;
  j.add("discrete", spec.discrete);
  if (spec.discrete) j.add("n_actions", spec.n_actions);
  else j.add("action_dim", spec.action_dim).add("low", -1.0).add("high", 1.0);
  return j.str();
}

}  // namespace cec::exporting
