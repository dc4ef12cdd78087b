// cec-run-policy: a standalone runner for an exported policy (cec export). It loads the file with
// torch::jit::load, reads the observation/action specs stored in the module, builds the matching
// environment (envs::Env of either suite) and drives it, keeping the memory across episodes; one
// line per episode, a summary. Episode e is the evaluator's episode e of run 0 for the same seed.
// Exported baselines (cec/baselines/baseline_export.h: their `interface` attribute) get their
// step interface: the previous action's reward, the episode starts and the run's first step.
// Depends on the environments and LibTorch only, not on the model code.
#include <torch/script.h>
#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/core/rng.h"
#include "cec/export/runner/policy_file.h"
#include "cec/core/runtime.h"
#include "envs/manip/manip_task_env.h"
#include "envs/maze/maze_env.h"

namespace {

const char* kUsage =
    "usage: cec-run-policy POLICY.pt --env TASK [--difficulty D] [--episodes N] [--seed S] [--horizon H]\n"
    "                      [--threads T]\n"
    "  POLICY.pt     a file written by `cec export`\n"
    "  --env         maze: goal_maze | obstructed_goal_maze | watermaze | irreversible_path;\n"
    "                manipulation: lift | can (the policy's observation keys must match the env's)\n"
    "  --difficulty  maze tasks: the task's difficulty knob (default: its test level)\n"
    "  --episodes    episodes to run (default 10); the memory is kept across them\n"
    "  --seed        seed of the episode draws (default 0): episode e is episode e of run 0 of\n"
    "                `cec eval` with eval.seed = S\n"
    "  --horizon     episode step limit (default: the task's)\n"
    "  --threads     LibTorch intra-op threads (default 1)\n";

using cec::runner::PolicySpec;

std::string shape_str(const std::vector<int64_t>& v) { return c10::str(torch::IntArrayRef(v)); }

struct EpisodeResult {
  bool success = false;
  double ret = 0.0;
  int64_t steps = 0;
};

// Prints one episode's line as it ends (flushed: a long run shows progress) and keeps its result.
void report(int64_t episode, const EpisodeResult& r, std::vector<EpisodeResult>& results) {
  results.push_back(r);
  std::printf("episode %lld: success %d return %.3f steps %lld\n", static_cast<long long>(episode), r.success ? 1 : 0,
              r.ret, static_cast<long long>(r.steps));
  std::fflush(stdout);
}

// The env the policy's observation spec asks for: a maze task (its rgb/symbolic keys set the
// view) or Lift/Can (cameras when the policy reads images).
std::unique_ptr<cec::envs::Env> make_env(const PolicySpec& spec, const std::string& path, const cec::core::Args& args) {
  const std::string task = args.get("--env");
  const int horizon = static_cast<int>(args.get_int("--horizon", 0));
  if (task == "lift" || task == "can") {
    cec::envs::manip::ManipEnvOptions o;
    o.task = cec::envs::manip::task_from_name(task, "--env");
    if (horizon > 0) o.horizon = horizon;
    for (const auto& sh : spec.shapes)
      if (sh.size() == 3) o.cameras = true, o.image_size = static_cast<int>(sh[1]);
    return std::make_unique<cec::envs::manip::ManipTaskEnv>(o);
  }
  cec::envs::maze::MazeEnvOptions o;
  o.task = task;
  o.difficulty = args.get_double("--difficulty", -1.0);
  o.horizon = horizon;
  bool rgb = false, sym = false;
  for (size_t i = 0; i < spec.keys.size(); ++i) {
    const auto& sh = spec.shapes[i];
    if (spec.keys[i] == "rgb" && sh.size() == 3) {
      rgb = true;
      o.height = static_cast<int>(sh[1]);
      o.width = static_cast<int>(sh[2]);
    } else if (spec.keys[i] == "symbolic" && sh.size() == 3) {
      sym = true;
      o.symbolic_size = static_cast<int>(sh[1]);
    } else {
      cec::fail_input(path, "obs['" + spec.keys[i] + "']", "maze observation keys: rgb [3, H, W], symbolic [C, S, S]",
                      "key '" + spec.keys[i] + "' " + shape_str(sh));
    }
  }
  using cec::envs::maze::ObservationMode;
  o.observation = rgb && sym ? ObservationMode::kRgbSymbolic : rgb ? ObservationMode::kRgb : ObservationMode::kSymbolic;
  return cec::envs::maze::make_env(o, "cec-run-policy");
}

// Episode e is reset as episode e of run 0 of `cec eval` with eval.seed = seed, so the runner and
// the evaluator play the same episodes (docs/export.md).
std::vector<EpisodeResult> run_episodes(torch::jit::Module& m, const PolicySpec& spec, const std::string& path,
                                        const cec::core::Args& args, int64_t episodes, uint64_t seed) {
  auto env = make_env(spec, path, args);
  const cec::envs::Spec& es = env->spec();
  const cec::envs::ActionSpec& as = es.action;
  if (spec.discrete != !as.continuous() || (spec.discrete ? spec.n_actions != as.num_actions : spec.action_dim != as.dim))
    cec::fail_input(path, "action_spec", "the actions of " + es.task + ": " + as.describe(),
                    spec.discrete ? std::to_string(spec.n_actions) + " discrete actions"
                                  : std::to_string(spec.action_dim) + "-D continuous actions");
  std::vector<int> fields;
  for (size_t i = 0; i < spec.keys.size(); ++i) {
    const int f = es.field(spec.keys[i]);
    if (f < 0) cec::fail_input(path, "obs['" + spec.keys[i] + "']", "a field of " + es.task, "no such field");
    const auto& os = es.observations[f];
    if (os.shape != spec.shapes[i] || spec.dtypes[i] != cec::core::dtype_name(os.dtype))
      cec::fail_input(path, "obs['" + spec.keys[i] + "']",
                      "the env's " + shape_str(os.shape) + " " + cec::core::dtype_name(os.dtype),
                      shape_str(spec.shapes[i]) + " " + spec.dtypes[i]);
    fields.push_back(f);
  }
  cec::runner::Stepper stepper(m, spec, path);
  std::vector<EpisodeResult> results;
  for (int64_t e = 0; e < episodes; ++e) {
    cec::envs::EpisodeConfig cfg;
    cfg.seed = cec::core::mix_seed(cec::core::mix_seed(seed, 0), static_cast<uint64_t>(e));
    const cec::envs::Observation* obs = &env->reset(cfg);
    stepper.episode_start = true;
    EpisodeResult r;
    for (bool done = false; !done;) {
      c10::Dict<std::string, torch::Tensor> d;
      for (size_t i = 0; i < fields.size(); ++i) {
        const auto& os = es.observations[fields[i]];
        std::vector<int64_t> shape{1};
        shape.insert(shape.end(), os.shape.begin(), os.shape.end());
        const auto dt = os.dtype == cec::core::DType::kUInt8 ? torch::kUInt8 : torch::kFloat32;
        d.insert(spec.keys[i], torch::from_blob(const_cast<uint8_t*>(obs->data(fields[i])), shape, dt).clone());
      }
      const torch::Tensor out = stepper.step(d);
      cec::envs::StepResult res;
      if (spec.discrete) {
        const int64_t action = out.item<int64_t>();
        stepper.prev = torch::full({1}, action, torch::kInt64);
        res = env->step(action);
      } else {
        const torch::Tensor a = out.reshape({-1}).to(torch::kFloat32).contiguous();
        res = env->step(std::vector<float>(a.data_ptr<float>(), a.data_ptr<float>() + a.numel()));
      }
      obs = res.obs;
      stepper.reward = res.reward;
      r.ret += res.reward;
      r.success = r.success || res.success;
      r.steps = res.info.episode_step;
      done = res.done;
    }
    report(e, r, results);
  }
  return results;
}

int run(const std::vector<std::string>& argv) {
  cec::core::Args args(argv);
  args.allow_only({"--env", "--difficulty", "--episodes", "--seed", "--horizon", "--threads"});
  const std::string path = args.positional(0, "POLICY.pt (a file written by `cec export`)");
  if (!args.has("--env")) cec::fail_input("arguments", "--env", "a task name", "none");
  const int64_t episodes = args.get_int("--episodes", 10);
  if (episodes < 1) cec::fail_input("arguments", "--episodes", "a positive integer", std::to_string(episodes));
  const uint64_t seed = static_cast<uint64_t>(args.get_int("--seed", 0));
  cec::core::init_runtime(static_cast<int>(args.get_int("--threads", 1)));

  cec::runner::LoadedPolicy loaded = cec::runner::load_policy_file(path);
  torch::jit::Module& m = loaded.module;
  const PolicySpec& spec = loaded.spec;
  torch::NoGradGuard no_grad;
  const std::string method = spec.baseline ? "method " + spec.method + ", " : "";
  std::printf("policy %s (%spreset %s), env %s, %lld episodes, seed %llu\n", path.c_str(), method.c_str(),
              spec.preset.c_str(), args.get("--env").c_str(), static_cast<long long>(episodes),
              static_cast<unsigned long long>(seed));
  const auto results = run_episodes(m, spec, path, args, episodes, seed);
  double successes = 0, ret = 0, steps = 0;
  for (const auto& r : results) {
    successes += r.success ? 1 : 0;
    ret += r.ret;
    steps += static_cast<double>(r.steps);
  }
  const double n = static_cast<double>(results.size());
  std::printf("summary: episodes %zu, success rate %.3f, mean return %.3f, mean steps %.1f\n", results.size(),
              successes / n, ret / n, steps / n);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cec::core::use_passive_openmp(argv);
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::printf("%s", kUsage);
    return args.empty() ? 2 : 0;
  }
  try {
    return run(args);
  } catch (const c10::Error& e) {
    std::fprintf(stderr, "cec-run-policy: %s\n", e.what_without_backtrace());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cec-run-policy: %s\n", e.what());
  }
  return 1;
}
