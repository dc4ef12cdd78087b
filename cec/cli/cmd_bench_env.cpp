// `cec bench env`: single-core steps/s of every maze task with the RGB and the symbolic views,
// plus the vectorised env on the thread pool; one JSON line per figure.
#include <time.h>

#include <chrono>
#include <cstdio>

#include "cec/cli/command.h"
#include "cec/core/json.h"
#include "cec/core/rng.h"
#include "envs/maze/maze_env.h"
#include "envs/vector_env.h"

namespace {

using namespace cec::envs;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU time of the calling thread: "per core" figures stay meaningful on a shared, loaded machine.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int run_bench_env(const std::vector<std::string>& argv) {
  const cec::core::Args args(argv);
  args.allow_only({"--steps", "--height", "--width", "--vector", "--threads", "--task"});
  const int64_t steps = args.get_int("--steps", 20000);
  const int height = static_cast<int>(args.get_int("--height", 72)), width = static_cast<int>(args.get_int("--width", 96));
  const int vector_n = static_cast<int>(args.get_int("--vector", 0));
  const int threads = static_cast<int>(args.get_int("--threads", 2));
  const std::string only = args.get("--task");
  for (const auto& task : maze::task_names()) {
    if (!only.empty() && task != only) continue;
    for (const auto mode : {maze::ObservationMode::kRgb, maze::ObservationMode::kSymbolic}) {
      const std::string obs = cec::core::enum_name(mode);
      maze::MazeEnvOptions o;
      o.task = task;
      o.observation = mode;
      o.height = height;
      o.width = width;
      auto env = maze::make_env(o, "cec bench env");
      cec::core::Rng rng(1);
      uint64_t episode = 0;
      int64_t episodes = 0;
      env->reset({episode++});
      // Random actions with auto-reset: resets (layout generation) are part of the cost.
      const auto t0 = Clock::now();
      const double c0 = thread_cpu_seconds();
      for (int64_t t = 0; t < steps; ++t) {
        if (env->step(rng.uniform_int(0, env->spec().action.num_actions - 1)).done) env->reset({episode++}), ++episodes;
      }
      const double cpu = thread_cpu_seconds() - c0;
      const double secs = seconds_since(t0);
      cec::core::JsonLine j;
      j.add("bench", "env").add("task", task).add("difficulty", maze::find_maze_env(*env)->difficulty());
      j.add("observation", obs);
      if (obs == "rgb") j.add("height", height).add("width", width);
      else j.add("symbolic_size", o.symbolic_size);
      j.add("threads", 1).add("steps", steps).add("episodes", episodes).add("wall_seconds", secs).add("cpu_seconds", cpu);
      j.add("steps_per_sec_per_core", steps / cpu).add("steps_per_sec_wall", steps / secs);
      if (obs == "rgb") j.add("target_per_core", 30000).add("dmlab_frames_per_sec", 250);
      std::printf("%s\n", j.str().c_str());
      std::fflush(stdout);

      if (vector_n > 0) {
        VectorEnv v({[&](int) { return maze::make_env(o, "cec bench env"); }}, {vector_n, threads, 0});
        v.reset();
        const int64_t vsteps = std::max<int64_t>(1, steps / vector_n);
        std::vector<int64_t> actions(vector_n);
        const auto t1 = Clock::now();
        for (int64_t t = 0; t < vsteps; ++t) {
          for (auto& a : actions) a = rng.uniform_int(0, v.spec().action.num_actions - 1);
          v.step(actions);
        }
        const double vs = seconds_since(t1);
        cec::core::JsonLine k;
        k.add("bench", "vector_env").add("task", task).add("observation", obs).add("num_envs", vector_n);
        k.add("threads", threads).add("env_steps", vsteps * vector_n).add("seconds", vs);
        k.add("env_steps_per_sec", vsteps * vector_n / vs);
        std::printf("%s\n", k.str().c_str());
        std::fflush(stdout);
      }
    }
  }
  return 0;
}

}  // namespace

CEC_COMMAND("bench env", "steps/s of the maze tasks (RGB 72x96 and symbolic views)",
            "cec bench env [--steps N=20000] [--height 72] [--width 96] [--task NAME]\n"
            "    [--vector N --threads T]\n"
            "One env on one core, random actions, auto-reset (layout generation included), the task's\n"
            "test difficulty; one JSON line per task and view (target: >= 30,000 steps/s per core with RGB).\n"
            "steps_per_sec_per_core divides by the thread's CPU time (robust on a shared machine);\n"
            "steps_per_sec_wall by elapsed time.\n"
            "--vector N also times a VectorEnv of N envs on T threads.",
            run_bench_env);
