// cec-run-policy: a standalone runner for an exported policy (cec export). It loads the file with
// torch::jit::load, reads the observation/action specs stored in the module, builds the matching
// environment and drives it, keeping the memory across episodes; one line per episode, a summary.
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
#include "cec/core/runtime.h"
#include "envs/manip/manip_env.h"
#include "envs/manip/scene.h"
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
    "  --seed        seed of the episode draws (default 0)\n"
    "  --horizon     episode step limit (default: the task's)\n"
    "  --threads     LibTorch intra-op threads (default 1)\n";

// What the module says about itself (attributes written by cec/export/policy_export).
struct PolicySpec {
  std::vector<std::string> keys, dtypes;
  std::vector<std::vector<int64_t>> shapes;
  bool discrete = true, uses_prev_action = false;
  int64_t n_actions = 0, action_dim = 0;
  std::string preset;
};

PolicySpec read_spec(const torch::jit::Module& m, const std::string& path) {
  for (const char* a : {"obs_keys", "obs_shapes", "obs_dtypes", "action_discrete", "n_actions", "action_dim",
                        "uses_prev_action", "preset"})
    if (!m.hasattr(a)) cec::fail_input(path, a, "the metadata of a cec exported policy", "a module without it");
  PolicySpec s;
  for (const auto& k : m.attr("obs_keys").toListRef()) s.keys.push_back(k.toStringRef());
  for (const auto& d : m.attr("obs_dtypes").toListRef()) s.dtypes.push_back(d.toStringRef());
  for (const auto& sh : m.attr("obs_shapes").toListRef()) s.shapes.push_back(sh.toIntVector());
  s.discrete = m.attr("action_discrete").toBool();
  s.uses_prev_action = m.attr("uses_prev_action").toBool();
  s.n_actions = m.attr("n_actions").toInt();
  s.action_dim = m.attr("action_dim").toInt();
  s.preset = m.attr("preset").toStringRef();
  return s;
}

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

// One policy step on B = 1: (action, new state).
struct Stepper {
  torch::jit::Module& module;
  c10::IValue state;
  torch::Tensor prev = torch::full({1}, -1, torch::kInt64);
  bool first = true;
  bool uses_prev;

  torch::Tensor step(const c10::Dict<std::string, torch::Tensor>& obs) {
    const torch::Tensor first_b = torch::full({1}, first, torch::kBool);
    auto out = module.forward({obs, uses_prev ? c10::IValue(prev) : c10::IValue(), first_b, state}).toTuple();
    state = out->elements()[1];
    first = false;
    return out->elements()[0].toTensor();
  }
};

std::vector<EpisodeResult> run_maze(torch::jit::Module& m, const PolicySpec& spec, const std::string& path,
                                    const cec::core::Args& args, int64_t episodes, uint64_t seed) {
  if (!spec.discrete)
    cec::fail_input(path, "action_spec", "discrete actions for a maze task", "continuous " + std::to_string(spec.action_dim) + "-D actions");
  cec::envs::maze::MazeEnvOptions o;
  o.task = args.get("--env");
  o.difficulty = args.get_double("--difficulty", -1.0);
  o.horizon = static_cast<int>(args.get_int("--horizon", 0));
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
  o.observation = rgb && sym ? "rgb+symbolic" : rgb ? "rgb" : "symbolic";
  auto env = cec::envs::maze::make_env(o, "cec-run-policy");
  const auto& es = env->spec();
  if (es.action.num_actions != spec.n_actions)
    cec::fail_input(path, "n_actions", std::to_string(es.action.num_actions) + " (the actions of " + o.task + ")",
                    std::to_string(spec.n_actions));
  std::vector<int> fields;
  for (size_t i = 0; i < spec.keys.size(); ++i) {
    const int f = es.field(spec.keys[i]);
    const auto& os = es.observations[f];
    if (os.shape != spec.shapes[i] || spec.dtypes[i] != cec::envs::dtype_name(os.dtype))
      cec::fail_input(path, "obs['" + spec.keys[i] + "']",
                      "the env's " + shape_str(os.shape) + " " + cec::envs::dtype_name(os.dtype),
                      shape_str(spec.shapes[i]) + " " + spec.dtypes[i]);
    fields.push_back(f);
  }

  Stepper stepper{m, m.run_method("initial_state", int64_t{1}), torch::full({1}, -1, torch::kInt64), true,
                  spec.uses_prev_action};
  std::vector<EpisodeResult> results;
  for (int64_t e = 0; e < episodes; ++e) {
    cec::envs::EpisodeConfig cfg;
    cfg.seed = cec::core::mix_seed(seed, static_cast<uint64_t>(e));
    const cec::envs::Observation* obs = &env->reset(cfg);
    EpisodeResult r;
    for (bool done = false; !done;) {
      c10::Dict<std::string, torch::Tensor> d;
      for (size_t i = 0; i < fields.size(); ++i) {
        const auto& os = es.observations[fields[i]];
        std::vector<int64_t> shape{1};
        shape.insert(shape.end(), os.shape.begin(), os.shape.end());
        const auto dt = os.dtype == cec::envs::DType::kUInt8 ? torch::kUInt8 : torch::kFloat32;
        d.insert(spec.keys[i],
                 torch::from_blob(const_cast<uint8_t*>(obs->data(fields[i])), shape, dt).clone());
      }
      const int64_t action = stepper.step(d).item<int64_t>();
      stepper.prev = torch::full({1}, action, torch::kInt64);
      const auto res = env->step(action);
      obs = res.obs;
      r.ret += res.reward;
      r.success = r.success || res.success;
      r.steps = res.info.episode_step;
      done = res.done;
    }
    report(e, r, results);
  }
  return results;
}

std::vector<EpisodeResult> run_manip(torch::jit::Module& m, const PolicySpec& spec, const std::string& path,
                                     const cec::core::Args& args, int64_t episodes, uint64_t seed) {
  namespace manip = cec::envs::manip;
  if (spec.discrete || spec.action_dim != 7)
    cec::fail_input(path, "action_spec", "continuous 7-D actions for a manipulation task",
                    spec.discrete ? "discrete actions" : std::to_string(spec.action_dim) + "-D actions");
  manip::ManipEnvOptions o;
  o.task = manip::task_from_name(args.get("--env"), "--env");
  if (args.get_int("--horizon", 0) > 0) o.horizon = static_cast<int>(args.get_int("--horizon", 0));
  for (size_t i = 0; i < spec.keys.size(); ++i) {
    if (spec.shapes[i].size() == 3) {
      o.cameras = true;
      o.image_size = static_cast<int>(spec.shapes[i][1]);
    }
  }
  manip::ManipEnv env(o);
  cec::core::Rng rng(seed);
  auto to_dict = [&](const manip::ManipObs& obs) {
    c10::Dict<std::string, torch::Tensor> d;
    for (size_t i = 0; i < spec.keys.size(); ++i) {
      const auto& key = spec.keys[i];
      const auto& sh = spec.shapes[i];
      if (sh.size() == 3) {
        const auto it = obs.images.find(key);
        if (it == obs.images.end() || sh[0] != 3 || sh[1] != obs.image_size || sh[2] != obs.image_size)
          cec::fail_input(path, "obs['" + key + "']", "a camera image of the env (3 x size x size)",
                          shape_str(sh) + (it == obs.images.end() ? " (no such camera)" : ""));
        const auto hwc = torch::from_blob(const_cast<uint8_t*>(it->second.data()), {sh[1], sh[2], 3}, torch::kUInt8);
        d.insert(key, hwc.permute({2, 0, 1}).unsqueeze(0).contiguous());
      } else {
        const auto it = obs.low_dim.find(key);
        if (it == obs.low_dim.end() || static_cast<int64_t>(it->second.size()) != sh[0])
          cec::fail_input(path, "obs['" + key + "']", "a low-dim key of the env with " + std::to_string(sh[0]) + " values",
                          it == obs.low_dim.end() ? "no such key" : std::to_string(it->second.size()) + " values");
        d.insert(key, torch::tensor(it->second, torch::kFloat64).to(torch::kFloat32).unsqueeze(0));
      }
    }
    return d;
  };
  Stepper stepper{m, m.run_method("initial_state", int64_t{1}), torch::full({1}, -1, torch::kInt64), true, false};
  std::vector<EpisodeResult> results;
  for (int64_t e = 0; e < episodes; ++e) {
    manip::ManipObs obs = env.reset(rng);
    EpisodeResult r;
    for (bool done = false; !done;) {
      const torch::Tensor a = stepper.step(to_dict(obs)).reshape({-1}).to(torch::kFloat64).contiguous();
      manip::Action action;
      for (int j = 0; j < 7; ++j) action[j] = a[j].item<double>();
      auto res = env.step(action);
      obs = std::move(res.obs);
      r.ret += res.reward;
      r.success = r.success || res.success;
      r.steps += 1;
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

  if (!std::filesystem::is_regular_file(path)) cec::fail_input(path, "", "a file written by `cec export`", "no such file");
  torch::jit::ExtraFilesMap extra{{"cec_metadata.json", ""}};
  torch::jit::Module m;
  try {
    m = torch::jit::load(path, torch::kCPU, extra);
  } catch (const c10::Error& e) {
    cec::fail_input(path, "", "a TorchScript file written by `cec export`", e.what_without_backtrace());
  }
  m.eval();
  const PolicySpec spec = read_spec(m, path);
  torch::NoGradGuard no_grad;
  const std::string env = args.get("--env");
  const bool manip_task = env == "lift" || env == "can";
  std::printf("policy %s (preset %s), env %s, %lld episodes, seed %llu\n", path.c_str(), spec.preset.c_str(),
              env.c_str(), static_cast<long long>(episodes), static_cast<unsigned long long>(seed));
  const auto results = manip_task ? run_manip(m, spec, path, args, episodes, seed)
                                  : run_maze(m, spec, path, args, episodes, seed);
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
