// `cec bench export`: one-step latency at batch 1 with a full memory of the exported TorchScript
// module against the native policy's act(), on the paper presets with random weights.
#include <torch/script.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>

#include "cec/cli/command.h"
#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/core/json.h"
#include "cec/core/rng.h"
#include "cec/export/policy_export.h"
#include "models/cec_policy.h"

namespace {

using cec::models::CecPolicy;
using cec::models::CecPolicyOptions;

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct ExportTiming {
  double wall_s, cpu_s;
};

template <class F>
ExportTiming time_steps(int64_t steps, F&& step) {
  for (int i = 0; i < 5; ++i) step();  // warm-up: allocator, weight copies, the JIT's profiling runs
  const auto w0 = std::chrono::steady_clock::now();
  const double c0 = cpu_now();
  for (int64_t i = 0; i < steps; ++i) step();
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(), cpu_now() - c0};
}

int run_bench_export(const std::vector<std::string>& argv) {
  cec::core::Args args(argv);
  args.allow_only({"--preset", "--steps"});
  const std::string preset = args.get("--preset", "maze");
  if (preset != "maze" && preset != "manip") cec::fail_input("cec bench export", "--preset", "maze or manip", preset);
  const int64_t steps = args.get_int("--steps", preset == "maze" ? 200 : 50);
  if (steps < 1) cec::fail_input("cec bench export", "--steps", "a positive integer", std::to_string(steps));
  torch::manual_seed(0);
  torch::NoGradGuard no_grad;
  CecPolicy policy(preset == "maze" ? CecPolicyOptions::maze() : CecPolicyOptions::manip());
  policy->eval();
  auto module = cec::exporting::export_policy(*policy);

  // A full memory: every slot valid, random keys and values, the same for both paths.
  auto native_state = policy->initial_state(1);
  for (auto& k : native_state.txl.k_bmd) k.normal_();
  for (auto& v : native_state.txl.v_bmd) v.normal_();
  native_state.txl.valid_bm.fill_(true);
  c10::IValue export_state = cec::exporting::to_state_dict(native_state.txl.clone());

  cec::models::ObsMap obs;
  c10::Dict<std::string, torch::Tensor> obs_dict;
  for (const auto& k : policy->observation_spec()) {
    std::vector<int64_t> shape{1};
    shape.insert(shape.end(), k.shape.begin(), k.shape.end());
    obs[k.key] = k.dtype == cec::core::DType::kUInt8 ? torch::randint(0, 256, shape, torch::kUInt8) : torch::randn(shape);
    obs_dict.insert(k.key, obs[k.key]);
  }
  const bool prev_on = policy->options().use_prev_action();
  const torch::Tensor prev = torch::zeros({1}, torch::kInt64);
  const torch::Tensor first = torch::zeros({1}, torch::kBool);
  cec::core::Rng rng(0);

  const ExportTiming native = time_steps(steps, [&] {
    policy->act(obs, prev_on ? prev : torch::Tensor(), first, native_state, /*deterministic=*/true, &rng);
  });
  const ExportTiming exported = time_steps(steps, [&] {
    auto out = module.forward({obs_dict, prev_on ? c10::IValue(prev) : c10::IValue(), first, export_state}).toTuple();
    export_state = out->elements()[1];
  });
  c10::IValue inplace_state = cec::exporting::to_state_dict(native_state.txl.clone());
  const ExportTiming inplace = time_steps(steps, [&] {
    auto out = module.get_method("step_inplace")({obs_dict, prev_on ? c10::IValue(prev) : c10::IValue(), first, inplace_state})
                   .toTuple();
    inplace_state = out->elements()[1];
  });
  const auto& t = policy->options().txl();
  auto line = [&](const std::string& path, const ExportTiming& tm) {
    cec::core::JsonLine j;
    j.add("bench", "export").add("figure", "step_ms").add("preset", preset).add("path", path).add("batch", 1);
    j.add("memory_slots", t.max_len()).add("hidden", t.hidden()).add("layers", t.layers());
    j.add("threads", static_cast<int64_t>(torch::get_num_threads())).add("steps", steps);
    j.add("value", tm.wall_s * 1e3 / static_cast<double>(steps)).add("wall_s", tm.wall_s).add("cpu_s", tm.cpu_s);
    std::printf("%s\n", j.str().c_str());
  };
  line("native_act", native);
  line("exported_forward", exported);
  line("exported_step_inplace", inplace);
  // Agreement at these sizes: the native step path reads fp16 weight copies (AVX-512 machines),
  // the export computes in fp32 throughout, so their distribution parameters differ slightly.
  auto s_native = native_state.clone();
  c10::IValue s_export = cec::exporting::to_state_dict(native_state.txl.clone());
  double diff = 0;
  for (int i = 0; i < 20; ++i) {
    const auto p = policy->step(obs, prev_on ? prev : torch::Tensor(), first, s_native);
    auto out = module.run_method("distribution", obs_dict, prev_on ? c10::IValue(prev) : c10::IValue(), first, s_export)
                   .toTuple();
    s_export = out->elements()[1];
    const auto params = out->elements()[0].toGenericDict();
    const auto mine = params.at(p.is_categorical() ? "logits" : "mix_logits").toTensor();
    const auto theirs = p.is_categorical() ? p.logits_na : p.mix_logits_nk;
    diff = std::max(diff, (mine - theirs).abs().max().item<double>());
  }
  std::printf("%s\n", cec::core::JsonLine()
                          .add("bench", "export").add("figure", "max_abs_logit_diff_vs_native_step").add("preset", preset)
                          .add("steps", 20).add("value", diff).str().c_str());
  std::printf("%s\n", cec::core::JsonLine()
                          .add("bench", "export").add("figure", "exported_over_native").add("preset", preset)
                          .add("value", exported.wall_s / native.wall_s).str().c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace

CEC_COMMAND("bench export", "step latency of the exported TorchScript policy vs the native act() (JSON lines)",
            "cec bench export [--preset maze|manip] [--steps N]\n"
            "  --preset  maze (IMPALA CNN 3x72x96, TXL 256/4/8, memory 500) or manip (2 cameras ResNet-18 84x84,\n"
            "            low-dim, TXL 400/2/8, memory 200, GMM); random weights, batch 1, full memory\n"
            "  --steps   timed steps per path (default 200 maze, 50 manip)\n"
            "Threads: CEC_THREADS (default all cores).",
            run_bench_export);
