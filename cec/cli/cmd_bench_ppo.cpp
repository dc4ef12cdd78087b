// `cec bench ppo`: PPO collection throughput end to end (env, batched inference, learning,
// recording) with the symbolic and the RGB view, the learner's encoder and unroll timed per frame,
// and a short learning curve on goal_maze 5 rooms.
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "cec/cli/command.h"
#include "cec/core/args.h"
#include "cec/core/json.h"
#include "cec/core/runtime.h"
#include "cec/rl/learning_curve.h"
#include "cec/rl/ppo_learner.h"
#include "envs/maze/maze_env.h"

namespace {

const char* kBenchPpoHelp = R"(cec bench ppo [--frames N] [--rgb-frames N] [--curve-frames N] [--out DIR] [--env-threads K]

Prints one JSON line per figure:
  ppo_fps (symbolic and rgb): frames/s of `cec collect ppo` end to end on goal_maze 5 rooms
    (16 envs, rollout 64, bptt 16, 4 epochs x 4 minibatches, recording on), with the seconds
    spent in the env, inference, learning and recording.
  ppo_learner_ms_per_frame (symbolic and rgb): milliseconds per frame, forward and forward +
    backward, on one learner minibatch (rollout * num_envs / minibatches frames) of the encoder
    alone with NCHW and with channels-last (NHWC) input, and of the actor-critic unroll (encoder,
    GRU, heads) as the learner runs it.
  ppo_learning_curve: success rate and return against frames on goal_maze 5 rooms (symbolic),
    the PNG written to DIR/curve/learning_curve.png.
  --frames N        frames per throughput figure, symbolic (default 16384)
  --rgb-frames N    frames for the RGB figure (default 4096)
  --curve-frames N  frames of the learning curve (default 300000; 0 skips it)
  --out DIR         scratch run folders (default runs/bench_ppo; replaced)
  --env-threads K   env worker threads (default 2))";

cec::rl::PpoOptions base(const std::string& obs, int env_threads) {
  cec::rl::PpoOptions o;
  o.env.task = "goal_maze";
  o.env.difficulty = 5;
  o.env.observation = *cec::core::enum_from_name<cec::envs::maze::ObservationMode>(obs);
  o.env.horizon = 300;
  o.num_envs = 16;
  o.env_threads = env_threads;
  o.rollout = 64;
  o.bptt = 16;
  o.epochs = 4;
  o.minibatches = 4;
  o.lr = 1e-3;
  o.checkpoint_every = 1000000;
  if (obs == "symbolic") o.hidden = 128, o.symbolic.out_dim(128);
  return o;
}

void throughput(const std::string& obs, int64_t frames, const std::string& dir, int env_threads) {
  auto o = base(obs, env_threads);
  o.total_frames = frames;
  std::filesystem::remove_all(dir);
  cec::rl::PpoLearner learner(o, dir, "cec bench ppo");
  learner.run(false);
  double env = 0, inf = 0, learn = 0, rec = 0, total = 0;
  int64_t counted = 0;
  const auto& h = learner.history();
  // The first update pays one-off allocation costs; it is left out when there are others.
  for (size_t i = h.size() > 1 ? 1 : 0; i < h.size(); ++i) {
    env += h[i].env_seconds, inf += h[i].inference_seconds, learn += h[i].learn_seconds, rec += h[i].record_seconds;
    total += double(o.num_envs * o.rollout) / h[i].fps;
    counted += o.num_envs * o.rollout;
  }
  cec::core::JsonLine j;
  j.add("bench", "ppo_fps").add("observation", obs).add("task", o.env.task).add("difficulty", o.env.difficulty)
      .add("num_envs", o.num_envs).add("env_threads", o.env_threads).add("torch_threads", torch::get_num_threads())
      .add("rollout", o.rollout).add("bptt", o.bptt).add("epochs", o.epochs).add("minibatches", o.minibatches)
      .add("hidden", o.hidden).add("frames", counted).add("frames_per_s", counted / total)
      .add("env_s", env).add("inference_s", inf).add("learn_s", learn).add("record_s", rec).add("total_s", total)
      .add("peak_rss_mb", double(cec::core::peak_rss_bytes()) / 1e6);
  std::printf("%s\n", j.str().c_str());
  std::fflush(stdout);
}

// The learner's arithmetic per frame on one minibatch (rollout * num_envs / minibatches frames),
// forward and forward + backward: the encoder alone with NCHW and with channels-last (NHWC)
// observations, then the whole actor-critic unroll (encoder, GRU, heads) as the learner runs it
// (bptt steps of minibatch / bptt chunks, which feeds the encoder NHWC itself).
void learner_timing(const std::string& obs, int env_threads) {
  const auto o = base(obs, env_threads);
  cec::rl::PolicyArch arch;
  arch.field = obs;
  const auto env = cec::envs::maze::make_env(o.env, "cec bench ppo");
  arch.obs_shape = env->spec().observations[env->spec().field(obs)].shape;
  arch.num_actions = env->spec().action.num_actions;
  arch.hidden = o.hidden;
  arch.impala = o.impala;
  arch.symbolic = o.symbolic;
  torch::manual_seed(0);
  auto net = cec::rl::build_actor_critic(arch);
  auto encoder = net->named_children()[0].value();  // "encoder"
  const int64_t B = int64_t(o.rollout) * o.num_envs / o.minibatches, L = o.bptt, C = B / L;
  std::vector<int64_t> shape{B};
  shape.insert(shape.end(), arch.obs_shape.begin(), arch.obs_shape.end());
  const auto x_nchw = torch::randint(0, 8, shape, torch::kUInt8);
  const auto first = torch::rand({L, C}) < 0.05;
  const auto h0 = torch::zeros({C, o.hidden});
  auto encode = [&](const torch::Tensor& x) {
    if (auto* impala = encoder->as<cec::models::ImpalaCnn>()) return impala->forward(x).sum();
    return encoder->as<cec::models::SymbolicEncoder>()->forward(x).sum();
  };
  auto time_it = [&](const std::function<torch::Tensor()>& f, bool backward) {
    const int reps = obs == "rgb" ? 3 : 10;
    auto once = [&] {
      if (backward) return f().backward();
      torch::NoGradGuard no_grad;
      f();
    };
    for (int i = 0; i < 2; ++i) once();  // warm-up
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) once();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps / B * 1e3;
  };
  auto print = [&](const char* part, const char* layout, const std::function<torch::Tensor()>& f) {
    cec::core::JsonLine j;
    j.add("bench", "ppo_learner_ms_per_frame").add("observation", obs).add("obs_shape", c10::str(arch.obs_shape))
        .add("part", part).add("layout", layout).add("batch", B).add("torch_threads", torch::get_num_threads())
        .add("forward", time_it(f, false)).add("forward_backward", time_it(f, true));
    std::printf("%s\n", j.str().c_str());
    std::fflush(stdout);
  };
  const auto x_nhwc = x_nchw.contiguous(at::MemoryFormat::ChannelsLast);
  print("encoder", "nchw", [&] { return encode(x_nchw); });
  print("encoder", "nhwc", [&] { return encode(x_nhwc); });
  print("unroll", "nhwc", [&] {
    auto u = net->unroll(x_nchw.view({L, C, x_nchw.size(1), x_nchw.size(2), x_nchw.size(3)}), h0, first);
    return u.logits_tna.sum() + u.values_tn.sum();
  });
}

void curve(int64_t frames, const std::string& dir, int env_threads) {
  auto o = base("symbolic", env_threads);
  o.total_frames = frames;
  o.record = false;
  o.checkpoint_every = 50;
  std::filesystem::remove_all(dir);
  cec::rl::PpoLearner learner(o, dir, "cec bench ppo");
  learner.run(false);
  const auto& h = learner.history();
  const int window = std::max<int>(1, int(h.size()) / 20);
  const auto success = cec::rl::smooth_by_episodes(h, window, true);
  const auto ret = cec::rl::smooth_by_episodes(h, window, false);
  std::string pts = "[";
  const size_t step = std::max<size_t>(1, h.size() / 20);
  for (size_t i = step - 1; i < h.size(); i += step) {
    char b[128];
    std::snprintf(b, sizeof b, "%s[%lld,%.3f,%.3f]", pts.size() > 1 ? "," : "", (long long)h[i].frames,
                  std::isnan(success[i]) ? 0.0 : success[i], std::isnan(ret[i]) ? 0.0 : ret[i]);
    pts += b;
  }
  pts += "]";
  double secs = 0;
  for (const auto& s : h) secs += double(o.num_envs * o.rollout) / s.fps;
  cec::core::JsonLine j;
  j.add("bench", "ppo_learning_curve").add("task", o.env.task).add("difficulty", o.env.difficulty)
      .add("observation", cec::core::enum_name(o.env.observation)).add("horizon", o.env.horizon).add("num_envs", o.num_envs)
      .add("rollout", o.rollout).add("lr", o.lr).add("frames", h.back().frames).add("seconds", secs)
      .add("final_success", success.back()).add("final_return", ret.back())
      .add("first_success", h.front().success_rate).add_raw("frames_success_return", pts)
      .add("png", learner.paths().curve());
  std::printf("%s\n", j.str().c_str());
}

int run_bench_ppo(const std::vector<std::string>& argv) {
  cec::core::Args args(argv);
  args.allow_only({"--frames", "--rgb-frames", "--curve-frames", "--out", "--env-threads"});
  const std::string out = args.get("--out", "runs/bench_ppo");
  const int threads = static_cast<int>(args.get_int("--env-threads", 2));
  throughput("symbolic", args.get_int("--frames", 16384), out + "/symbolic", threads);
  throughput("rgb", args.get_int("--rgb-frames", 4096), out + "/rgb", threads);
  for (const char* obs : {"symbolic", "rgb"}) learner_timing(obs, threads);
  const int64_t cf = args.get_int("--curve-frames", 300000);
  if (cf > 0) curve(cf, out + "/curve", threads);
  return 0;
}

}  // namespace

CEC_COMMAND("bench ppo", "PPO collection frames/s (symbolic, RGB) and a goal_maze learning curve", kBenchPpoHelp, run_bench_ppo);
