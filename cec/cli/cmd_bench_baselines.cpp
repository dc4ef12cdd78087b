// `cec bench baselines CONFIG... [--steps N] [--warmup N]`: training throughput of the baselines
// on their real data and configs: samples/s and updates/s of Algorithm::update, one JSON line per
// config (the same code path as `cec train`, without metrics or checkpoints).
#include <chrono>
#include <future>
#include <cstdio>

#include "cec/baselines/baseline_config.h"
#include "cec/baselines/baseline_trainer.h"
#include "cec/cli/command.h"
#include "cec/config/train_config_file.h"
#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/core/json.h"
#include "cec/core/runtime.h"

namespace {

const char* kBenchBaselinesHelp = R"(cec bench baselines CONFIG... [--steps 50] [--warmup 5] [--worker-thread] [key.sub=value ...]

For each baseline training config (method dt, at, bc_rnn, bcq or cql; e.g.
scripts/configs/train_bcq_lift.yaml), loads its data, builds the method with its options and times
--steps updates after --warmup untimed ones, the batches drawn as `cec train` draws them. Prints one
JSON line per config: method, threads, samples per update (transitions, window steps or trajectory
steps), updates/s, samples/s, and the data size. Overrides apply to every config.
--worker-thread runs the updates on a thread of their own, as the maze experiment runner trains
its methods side by side (the JSON's "updates_on" says which). CEC_THREADS sets the thread count;
MALLOC_ARENA_MAX, when set, replaces the runtime's one glibc arena (docs/benchmarks.md).)";

int run_bench_baselines(const std::vector<std::string>& argv) {
  cec::core::Args args(argv, {"--worker-thread"});
  args.allow_only({"--steps", "--warmup", "--worker-thread"});
  const bool worker_thread = args.has("--worker-thread");
  const long long steps = args.get_int("--steps", 50), warmup = args.get_int("--warmup", 5);
  if (steps <= 0) cec::fail_input("command line", "--steps", "a positive count", std::to_string(steps));
  if (warmup < 0) cec::fail_input("command line", "--warmup", "0 or more", std::to_string(warmup));
  if (args.positionals().empty()) cec::fail_input("command line", "CONFIG", "one or more baseline configs", "none");
  for (const std::string& file : args.positionals()) {
    const auto config = cec::config::load_baseline_config(file, args.overrides());
    cec::baselines::validate(config, file);
    const auto data = cec::baselines::load_training_data(config, file);
    auto algorithm = cec::baselines::make_algorithm(config);
    algorithm->prepare(data);
    int64_t data_steps = 0;
    for (const auto& t : data) data_steps += t.length();
    double secs = 0;
    auto timed_updates = [&] {
      int64_t s = 0;
      for (; s < warmup; ++s) {
        auto rng = cec::baselines::BaselineTrainer::step_rng(config.train.seed, s);
        algorithm->update(data, rng);
      }
      const auto t0 = std::chrono::steady_clock::now();
      for (int64_t i = 0; i < steps; ++i, ++s) {
        auto rng = cec::baselines::BaselineTrainer::step_rng(config.train.seed, s);
        algorithm->update(data, rng);
      }
      secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    if (worker_thread)
      std::async(std::launch::async, timed_updates).get();  // rethrows an update's error
    else
      timed_updates();
    const int64_t per_update = algorithm->samples_per_update(data);
    std::printf("%s\n", cec::core::JsonLine()
                            .add("bench", "baselines")
                            .add("config", file)
                            .add("method", config.method)
                            .add("threads", cec::core::compute_threads())
                            .add("updates_on", worker_thread ? "worker thread" : "main thread")
                            .add("trajectories", static_cast<int64_t>(data.size()))
                            .add("data_steps", data_steps)
                            .add("samples_per_update", per_update)
                            .add("updates", static_cast<int64_t>(steps))
                            .add("seconds", secs)
                            .add("updates_per_s", static_cast<double>(steps) / secs)
                            .add("samples_per_s", static_cast<double>(steps * per_update) / secs)
                            .str()
                            .c_str());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

CEC_COMMAND("bench baselines", "training throughput of DT, AT, BC-RNN, BCQ and CQL (samples/s)", kBenchBaselinesHelp, run_bench_baselines);
