// Demonstration recording (see demo_recorder.h).
#include "envs/manip/demo_recorder.h"

namespace cec::envs::manip {

DemoRecord record_demo(ManipEnv& env, const OperatorProfile& op, core::Rng& rng, int max_steps) {
  DemoRecord rec;
  rec.operator_name = op.name;
  rec.skill = op.skill;
  rec.obs.push_back(env.reset(rng));
  Demonstrator demo(op, rng.next_u64());
  demo.reset(env);
  for (int t = 0; t < max_steps; ++t) {
    rec.states.push_back(env.state());
    const Action a = demo.act(env);
    ManipStep step = env.step(a);
    rec.actions.push_back(a);
    rec.rewards.push_back(step.reward);
    rec.obs.push_back(std::move(step.obs));
    rec.dones.push_back(step.success ? 1 : 0);
    if (step.success) {
      rec.success = true;
      break;
    }
  }
  if (!rec.dones.empty()) rec.dones.back() = 1;
  rec.regrasps = demo.regrasps();
  return rec;
}

}  // namespace cec::envs::manip
