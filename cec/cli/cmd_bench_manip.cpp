// `cec bench manip`: control steps/s (20 Hz actions, 25 physics steps each) of Lift and Can with
// low-dim observations only and with both 84x84 cameras; one JSON line per figure.
#include <chrono>
#include <cstdio>

#include "cec/cli/command.h"
#include "cec/core/error.h"
#include "cec/core/json.h"
#include "cec/core/rng.h"
#include "envs/manip/demonstrator.h"

namespace {

using namespace cec::envs::manip;
using Clock = std::chrono::steady_clock;

int run_bench_manip(const std::vector<std::string>& argv) {
  const cec::core::Args args(argv);
  args.allow_only({"--steps", "--task"});
  const int64_t steps = args.get_int("--steps", 1000);
  if (steps <= 0) cec::fail_input("cec bench manip", "--steps", "> 0", std::to_string(steps));
  const std::string only = args.get("--task");
  for (const Task task : {Task::Lift, Task::Can}) {
    if (!only.empty() && task_from_name(only, "cec bench manip") != task) continue;
    for (const bool cameras : {false, true}) {
      ManipEnvOptions o;
      o.task = task;
      o.cameras = cameras;
      ManipEnv env(o);
      cec::core::Rng rng(1);
      // The better operator drives the arm, so contacts and grasps are part of the cost.
      const OperatorProfile op = operator_by_name("better_operator_1");
      Demonstrator demo(op, 1);
      env.reset(rng);
      demo.reset(env);
      int64_t episodes = 0;
      const auto t0 = Clock::now();
      for (int64_t t = 0; t < steps; ++t) {
        if (env.step(demo.act(env)).done) {
          env.reset(rng);
          demo.reset(env);
          ++episodes;
        }
      }
      const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
      cec::core::JsonLine j;
      j.add("bench", "manip").add("task", task_name(task));
      j.add("observation", cameras ? "low_dim+agentview+eye_in_hand" : "low_dim");
      if (cameras) j.add("image_size", o.image_size);
      j.add("control_freq", o.control_freq).add("substeps", env.substeps()).add("threads", 1);
      j.add("steps", steps).add("episodes", episodes).add("seconds", secs);
      j.add("control_steps_per_sec", steps / secs);
      std::printf("%s\n", j.str().c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace

CEC_COMMAND("bench manip", "control steps/s of the manipulation tasks, low-dim and with cameras",
            "usage: cec bench manip [--steps 1000] [--task lift|can]\n", run_bench_manip);
