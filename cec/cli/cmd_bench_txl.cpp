// `cec bench txl`: speed of the Transformer-XL backbone on the paper's two presets: training
// tokens/s, one-step inference latency at batch 1 with a full memory, batched inference steps/s.
#include <torch/torch.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <string>
#include <vector>

#include "cec/cli/command.h"
#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/json.h"
#include "cec/dist/grad_sync.h"
#include "cec/dist/group.h"
#include "cec/dist/launch.h"
#include "models/kernels/step_kernels.h"
#include "models/transformer_xl.h"

namespace {

using cec::models::TransformerXL;
using cec::models::TransformerXLOptions;
using cec::models::TxlState;

struct Preset {
  std::string name;
  TransformerXLOptions options;
  int64_t batch, chunks;
  double lr;
};

Preset preset_named(const std::string& name) {
  if (name == "maze")
    return {name, TransformerXLOptions().hidden(256).layers(4).heads(8).context_len(500).memory_size(1000), 4, 2, 5e-4};
  if (name == "manip")
    return {name, TransformerXLOptions().hidden(400).layers(2).heads(8).context_len(200).memory_size(400), 1, 4, 1e-4};
  cec::fail_input("cec bench txl", "--preset", "maze or manip", name);
}

// Wall-clock and process CPU time of a timed region. On a shared machine the CPU time shows how
// much of the wall time the process actually ran.
struct Timer {
  std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  double cpu0 = cpu_now();
  static double cpu_now() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); }
  double cpu() const { return cpu_now() - cpu0; }
};

struct TxlTiming {
  double wall_s, cpu_s;
  double median_wall_s = 0;  // of one repetition (train: one iteration)
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

cec::core::JsonLine base_line(const Preset& p, const std::string& figure, int64_t batch) {
  const auto& o = p.options;
  cec::core::JsonLine j;
  j.add("bench", "txl").add("figure", figure).add("preset", p.name).add("hidden", o.hidden()).add("layers", o.layers());
  j.add("heads", o.heads()).add("context_len", o.context_len()).add("memory_size", o.memory_size());
  j.add("batch", batch).add("threads", static_cast<int64_t>(torch::get_num_threads()));
  // Which kernel bodies ran (models/kernels/step_kernels.h): AVX-512, AVX2 or portable, and whether
  // step() read fp16 weight copies (CEC_FAST_KERNELS=1).
  namespace k = cec::models::kernels;
  j.add("kernels", k::has_avx512() ? "avx512" : k::fp32_isa_name(k::fp32_isa()));
  j.add("fp16_weights", k::fp16_step_enabled());
  return j;
}

// One optimiser step over a batch of sequences: every chunk with the memory carried along, one
// backward through all of them, AdamW.
struct DpTiming {
  double median_wait_s = 0;  // gradient all-reduce not hidden behind backward, per step
};

TxlTiming train_time(const Preset& p, TransformerXL& model, int64_t iters, cec::dist::GradientSync* sync = nullptr,
                  int64_t batch = 0, DpTiming* dp = nullptr) {
  const auto& o = p.options;
  const int64_t B = batch > 0 ? batch : p.batch;
  torch::optim::AdamW opt(model->parameters(), torch::optim::AdamWOptions(p.lr).weight_decay(0.0));
  const int64_t T = o.context_len();
  const torch::Tensor x = torch::randn({B, p.chunks * T, o.hidden()});
  const torch::Tensor target = torch::randn({B, p.chunks * T, o.hidden()});
  torch::Tensor first = torch::zeros({B, p.chunks * T}, torch::kBool);
  first.select(1, 0).fill_(true);
  std::vector<double> waits;
  auto iteration = [&] {
    opt.zero_grad();
    TxlState state = model->initial_state(B);
    torch::Tensor loss = torch::zeros({});
    for (int64_t c = 0; c < p.chunks; ++c) {
      auto [y, next] = model->forward(x.narrow(1, c * T, T), first.narrow(1, c * T, T), state);
      loss = loss + (y - target.narrow(1, c * T, T)).pow(2).mean();
      state = next;
    }
    if (sync) sync->prepare();
    loss.backward();
    if (sync) {
      sync->finish();
      waits.push_back(sync->last_wait_s());
    }
    opt.step();
  };
  iteration();  // warm-up: allocator and weight layout
  const Timer timer;
  std::vector<double> walls;
  for (int64_t i = 0; i < iters; ++i) {
    const Timer one;
    iteration();
    walls.push_back(one.wall());
  }
  if (dp && waits.size() > 1) dp->median_wait_s = median(std::vector<double>(waits.begin() + 1, waits.end()));
  return {timer.wall(), timer.cpu(), median(walls)};
}

// Time of `steps` step() calls at `batch` rows after the memory was filled.
TxlTiming step_time(const Preset& p, TransformerXL& model, int64_t batch, int64_t steps) {
  const auto& o = p.options;
  torch::NoGradGuard no_grad;
  TxlState state = model->initial_state(batch);
  const int64_t M = o.max_len();
  for (int64_t t = 0; t < M; t += o.context_len()) {
    const int64_t len = std::min(o.context_len(), M - t);
    state = model->forward(torch::randn({batch, len, o.hidden()}), torch::zeros({batch, len}, torch::kBool), state).second;
  }
  cec::check(state.valid_bm.all().item<bool>(), "bench txl: memory not full");
  const torch::Tensor x = torch::randn({batch, o.hidden()});
  const torch::Tensor first = torch::zeros({batch}, torch::kBool);
  for (int64_t i = 0; i < 20; ++i) model->step(x, first, state);
  const Timer timer;
  for (int64_t i = 0; i < steps; ++i) model->step(x, first, state);
  return {timer.wall(), timer.cpu()};
}

// One rank of the data-parallel training figure (`--ranks N` starts N of these through
// dist::launch_local): the preset's batch split over the ranks, gradients all-reduced by
// GradientSync as `cec train` does. Rank 0 writes the JSON line to `out`.
int dp_rank(const Preset& p, int64_t iters, const std::shared_ptr<cec::dist::Group>& shared, const std::string& out) {
  cec::dist::Group& group = *shared;
  if (p.batch % group.world_size() != 0)
    cec::fail_input("cec bench txl", "--ranks", "a divisor of the preset's batch " + std::to_string(p.batch),
                    std::to_string(group.world_size()));
  const int64_t local = p.batch / group.world_size();
  torch::manual_seed(0);
  TransformerXL model(p.options);
  cec::dist::GradientSync sync(shared, model->parameters(), int64_t(4) << 20);
  DpTiming dp;
  const TxlTiming t = train_time(p, model, iters, &sync, local, &dp);
  // The all-reduce of every gradient alone (no backward to hide behind), per step.
  int64_t numel = 0;
  for (const auto& q : model->parameters()) numel += q.numel();
  torch::Tensor flat = torch::zeros({numel});
  std::vector<double> ar;
  for (int64_t i = 0; i < iters + 1; ++i) {
    const Timer one;
    group.all_reduce_sum(flat, "bench all-reduce");
    if (i > 0) ar.push_back(one.wall());
  }
  // The job's step time is its slowest rank's.
  torch::Tensor walls = torch::zeros({group.world_size()}, torch::kFloat64);
  walls[group.rank()] = t.median_wall_s;
  group.all_reduce_sum(walls, "bench timing");
  const double step_s = walls.max().item<double>();
  if (group.is_lead()) {
    const double tokens = static_cast<double>(p.batch * p.chunks * p.options.context_len());
    const std::string line = base_line(p, "train_tokens_per_s", p.batch)
                                 .add("ranks", static_cast<int64_t>(group.world_size()))
                                 .add("batch_per_rank", local)
                                 .add("chunks", p.chunks).add("iters", iters)
                                 .add("value", tokens / step_s)
                                 .add("allreduce_wait_ms_per_step", dp.median_wait_s * 1e3)
                                 .add("allreduce_ms_per_step", median(ar) * 1e3)
                                 .add("gradient_mb", static_cast<double>(numel) * 4.0 / (1 << 20))
                                 .add("buckets", sync.buckets())
                                 .str();
    if (out.empty()) std::printf("%s\n", line.c_str());
    else cec::core::atomic_write_text(out, line + "\n");
  }
  return 0;
}

int run_bench_txl(const std::vector<std::string>& argv) {
  cec::core::Args args(argv);
  args.allow_only({"--preset", "--figure", "--iters", "--steps", "--ranks", "--dp-out"});
  const Preset p = preset_named(args.get("--preset", "maze"));
  const std::string figure = args.get("--figure", "all");
  if (figure != "all" && figure != "train" && figure != "step" && figure != "batched")
    cec::fail_input("cec bench txl", "--figure", "all, train, step or batched", figure);
  const int64_t iters = args.get_int("--iters", 10), steps = args.get_int("--steps", 2000);
  if (iters < 1) cec::fail_input("cec bench txl", "--iters", "a positive integer", std::to_string(iters));
  if (steps < 10) cec::fail_input("cec bench txl", "--steps", "an integer >= 10", std::to_string(steps));
  const int64_t ranks = args.get_int("--ranks", 1);
  if (ranks < 1) cec::fail_input("cec bench txl", "--ranks", "a positive integer", std::to_string(ranks));
  if (const auto group = cec::dist::world()) return dp_rank(p, iters, group, args.get("--dp-out"));
  if (ranks > 1) {
    if (p.batch % ranks != 0)
      cec::fail_input("cec bench txl", "--ranks", "a divisor of the preset's batch " + std::to_string(p.batch),
                      std::to_string(ranks));
    // The same global batch two ways: 1 process with `ranks` threads, then `ranks` processes with
    // one thread each (a local data-parallel job).
    torch::set_num_threads(static_cast<int>(ranks));
    torch::manual_seed(0);
    TransformerXL model(p.options);
    const TxlTiming t = train_time(p, model, iters);
    const double tokens = static_cast<double>(p.batch * p.chunks * p.options.context_len());
    const double single = tokens / t.median_wall_s;
    std::printf("%s\n", base_line(p, "train_tokens_per_s", p.batch).add("ranks", int64_t(1)).add("chunks", p.chunks)
                            .add("iters", iters).add("value", single).str().c_str());
    std::fflush(stdout);
    const std::string out = (std::filesystem::temp_directory_path() /
                             ("cec-bench-dp-" + std::to_string(::getpid()) + ".json")).string();
    ::setenv("CEC_THREADS", "1", 1);
    cec::dist::LaunchOptions lo;
    lo.nproc = static_cast<int>(ranks);
    const int code = cec::dist::launch_local(
        lo, {"cec", "bench", "txl", "--preset", p.name, "--figure", "train", "--iters", std::to_string(iters),
             "--ranks", std::to_string(ranks), "--dp-out", out});
    if (code != 0) return code;
    std::string line = cec::core::read_text(out);
    std::filesystem::remove(out);
    std::printf("%s", line.c_str());
    const size_t at = line.find("\"value\": ");
    const double dp = at == std::string::npos ? 0.0 : std::atof(line.c_str() + at + 9);
    std::printf("%s\n", cec::core::JsonLine().add("bench", "txl").add("figure", "dp_speedup").add("preset", p.name)
                            .add("ranks", ranks).add("value", single > 0 ? dp / single : 0.0).str().c_str());
    return 0;
  }
  torch::manual_seed(0);
  TransformerXL model(p.options);
  if (figure == "all" || figure == "train") {
    const TxlTiming t = train_time(p, model, iters);
    const double tokens_per_iter = static_cast<double>(p.batch * p.chunks * p.options.context_len());
    // value: at the median iteration time (robust to other tenants of a shared VM); mean_value:
    // over the whole timed region.
    std::printf("%s\n", base_line(p, "train_tokens_per_s", p.batch)
                            .add("chunks", p.chunks).add("iters", iters)
                            .add("value", tokens_per_iter / t.median_wall_s)
                            .add("mean_value", tokens_per_iter * static_cast<double>(iters) / t.wall_s)
                            .add("wall_s", t.wall_s).add("cpu_s", t.cpu_s).str().c_str());
  }
  if (figure == "all" || figure == "step") {
    const TxlTiming t = step_time(p, model, 1, steps);
    std::printf("%s\n", base_line(p, "infer_ms_per_step", 1).add("steps", steps).add("value", t.wall_s * 1e3 / steps)
                            .add("wall_s", t.wall_s).add("cpu_s", t.cpu_s).str().c_str());
  }
  if (figure == "all" || figure == "batched") {
    const int64_t batch = 20, n = std::max<int64_t>(10, steps / 10);
    const TxlTiming t = step_time(p, model, batch, n);
    std::printf("%s\n", base_line(p, "batched_steps_per_s", batch)
                            .add("steps", n).add("value", static_cast<double>(batch * n) / t.wall_s)
                            .add("wall_s", t.wall_s).add("cpu_s", t.cpu_s).str().c_str());
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace

CEC_COMMAND("bench txl", "Transformer-XL training and inference speed (one JSON line per figure)",
            "cec bench txl [--preset maze|manip] [--figure all|train|step|batched] [--iters N] [--steps N]\n"
            "  --preset   maze: hidden 256, 4 layers, 8 heads, context 500, memory 1000, batch 4, 2 chunks\n"
            "             manip: hidden 400, 2 layers, 8 heads, context 200, memory 400, batch 1, 4 chunks\n"
            "  --figure   which figure(s) to measure (default all)\n"
            "  --iters    timed training iterations (default 10; the figure is at the median iteration)\n"
            "  --steps    timed inference steps (default 2000 at batch 1, a tenth of it at batch 20)\n"
            "  --ranks N  the training figure as 1 process x N threads and as N processes x 1 thread (a local\n"
            "             data-parallel job, gradients all-reduced in buckets during backward), with the\n"
            "             all-reduce time per step and the speed-up (docs/distributed.md)\n"
            "Threads: CEC_THREADS (default all cores).",
            run_bench_txl);
