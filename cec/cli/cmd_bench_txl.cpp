// `cec bench txl`: speed of the Transformer-XL backbone on the paper's two presets: training
// tokens/s, one-step inference latency at batch 1 with a full memory, batched inference steps/s.
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <string>
#include <vector>

#include "cec/cli/command.h"
#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/core/json.h"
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

struct Timing {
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
  return j;
}

// One optimiser step over a batch of sequences: every chunk with the memory carried along, one
// backward through all of them, AdamW.
Timing train_time(const Preset& p, TransformerXL& model, int64_t iters) {
  const auto& o = p.options;
  torch::optim::AdamW opt(model->parameters(), torch::optim::AdamWOptions(p.lr).weight_decay(0.0));
  const int64_t T = o.context_len();
  const torch::Tensor x = torch::randn({p.batch, p.chunks * T, o.hidden()});
  const torch::Tensor target = torch::randn({p.batch, p.chunks * T, o.hidden()});
  torch::Tensor first = torch::zeros({p.batch, p.chunks * T}, torch::kBool);
  first.select(1, 0).fill_(true);
  auto iteration = [&] {
    opt.zero_grad();
    TxlState state = model->initial_state(p.batch);
    torch::Tensor loss = torch::zeros({});
    for (int64_t c = 0; c < p.chunks; ++c) {
      auto [y, next] = model->forward(x.narrow(1, c * T, T), first.narrow(1, c * T, T), state);
      loss = loss + (y - target.narrow(1, c * T, T)).pow(2).mean();
      state = next;
    }
    loss.backward();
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
  return {timer.wall(), timer.cpu(), median(walls)};
}

// Time of `steps` step() calls at `batch` rows after the memory was filled.
Timing step_time(const Preset& p, TransformerXL& model, int64_t batch, int64_t steps) {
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

int run_bench_txl(const std::vector<std::string>& argv) {
  cec::core::Args args(argv);
  args.allow_only({"--preset", "--figure", "--iters", "--steps"});
  const Preset p = preset_named(args.get("--preset", "maze"));
  const std::string figure = args.get("--figure", "all");
  if (figure != "all" && figure != "train" && figure != "step" && figure != "batched")
    cec::fail_input("cec bench txl", "--figure", "all, train, step or batched", figure);
  const int64_t iters = args.get_int("--iters", 10), steps = args.get_int("--steps", 2000);
  if (iters < 1) cec::fail_input("cec bench txl", "--iters", "a positive integer", std::to_string(iters));
  if (steps < 10) cec::fail_input("cec bench txl", "--steps", "an integer >= 10", std::to_string(steps));
  torch::manual_seed(0);
  TransformerXL model(p.options);
  if (figure == "all" || figure == "train") {
    const Timing t = train_time(p, model, iters);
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
    const Timing t = step_time(p, model, 1, steps);
    std::printf("%s\n", base_line(p, "infer_ms_per_step", 1).add("steps", steps).add("value", t.wall_s * 1e3 / steps)
                            .add("wall_s", t.wall_s).add("cpu_s", t.cpu_s).str().c_str());
  }
  if (figure == "all" || figure == "batched") {
    const int64_t batch = 20, n = std::max<int64_t>(10, steps / 10);
    const Timing t = step_time(p, model, batch, n);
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
            "Threads: CEC_THREADS (default all cores).",
            run_bench_txl);
