// Shared checks of the discrete-action env interface.
#include "envs/env.h"

#include "cec/core/error.h"

namespace cec::envs {

void check_action(const Spec& spec, int64_t action, const std::string& where) {
  if (action >= 0 && action < spec.num_actions) return;
  std::string valid = "an integer in [0, " + std::to_string(spec.num_actions) + "):";
  for (int i = 0; i < spec.num_actions; ++i)
    valid += " " + std::to_string(i) + "=" + (i < static_cast<int>(spec.action_names.size()) ? spec.action_names[i] : "?");
  fail_input(where, "action", valid, std::to_string(action));
}

}  // namespace cec::envs
