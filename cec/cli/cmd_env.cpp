// `cec env render` (a picture or a video of a maze task) and `cec env show` (spec and text grid).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cstdio>

#include "cec/cli/command.h"
#include "cec/core/yaml_bind.h"
#include "cec/core/error.h"
#include "cec/core/rng.h"
#include "envs/maze/map_render.h"
#include "envs/maze/maze_env.h"
#include "envs/maze/oracle.h"

namespace {

using namespace cec::envs;
using namespace cec::envs::maze;

MazeEnvOptions options_from(const cec::core::Args& args, const std::string& where) {
  MazeEnvOptions o = cec::config::load_options<MazeEnvOptions>(args.get("--config"), args.overrides());
  o.task = args.positional(0, "TASK (" + [] {
    std::string s;
    for (const auto& t : task_names()) s += (s.empty() ? "" : " | ") + t;
    return s;
  }() + ")");
  if (args.has("--difficulty")) o.difficulty = args.get_double("--difficulty", -1);
  (void)where;
  return o;
}

cv::Mat to_bgr(const Image& im) {
  cv::Mat rgb(im.height, im.width, CV_8UC3, const_cast<uint8_t*>(im.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

// The ego view (RGB scaled up, or the symbolic grid) beside the top-down map.
Image frame_of(const MazeEnv& env, int scale, const std::string& view) {
  std::vector<Image> parts;
  const Spec& s = env.spec();
  const int rgb = s.field("rgb"), sym = s.field("symbolic");
  if (view != "map") {
    if (rgb >= 0)
      parts.push_back(chw_to_image(env.observation().data(rgb), static_cast<int>(s.observations[rgb].shape[1]),
                                   static_cast<int>(s.observations[rgb].shape[2]), scale));
    if (sym >= 0)
      parts.push_back(symbolic_to_image(env.observation().data(sym), static_cast<int>(s.observations[sym].shape[1]),
                                        8 * scale / 2));
  }
  if (view != "ego") {
    const int cell_px = std::max(4, (72 * scale) / std::max(env.world().grid.height, 1));
    parts.push_back(render_map(env.world(), env.pose(), cell_px));
  }
  return hstack(parts);
}

int run_render(const std::vector<std::string>& argv) {
  const cec::core::Args args(argv);
  args.allow_only({"--difficulty", "--out", "--seed", "--steps", "--policy", "--view", "--scale", "--fps", "--config"});
  const std::string out = args.get("--out");
  if (out.empty()) cec::fail_input("cec env render", "--out", "FILE.png, FILE.mp4 or FILE.avi", "nothing");
  const std::string ext = out.size() >= 4 ? out.substr(out.size() - 4) : "";
  const bool video = ext == ".mp4" || ext == ".avi";
  if (!video && ext != ".png") cec::fail_input("cec env render", "--out", "a name ending in .png, .mp4 or .avi", out);
  const std::string view = args.get("--view", "both");
  if (view != "both" && view != "ego" && view != "map") cec::fail_input("cec env render", "--view", "both, ego or map", view);
  const std::string policy = args.get("--policy", "oracle");
  if (policy != "oracle" && policy != "random") cec::fail_input("cec env render", "--policy", "oracle or random", policy);
  const int scale = static_cast<int>(args.get_int("--scale", 4));
  if (scale < 1 || scale > 16) cec::fail_input("cec env render", "--scale", "an integer in [1, 16]", std::to_string(scale));
  const uint64_t seed = static_cast<uint64_t>(args.get_int("--seed", 0));

  MazeEnv env(options_from(args, "cec env render"), "cec env render");
  env.reset({seed});
  if (!video) {
    if (!cv::imwrite(out, to_bgr(frame_of(env, scale, view)))) cec::fail_input("cec env render", "--out", "a writable file", out);
    std::printf("wrote %s (%s, difficulty %g, seed %llu)\n", out.c_str(), env.task().name.c_str(), env.difficulty(),
                static_cast<unsigned long long>(seed));
    return 0;
  }
  const int steps = static_cast<int>(args.get_int("--steps", env.spec().horizon));
  const double fps = args.get_double("--fps", 15);
  Image first = frame_of(env, scale, view);
  // Debian's OpenCV writes MPEG-4 part 2 ("mp4v") into .mp4 through FFmpeg, and Motion-JPEG into .avi.
  const int fourcc = ext == ".mp4" ? cv::VideoWriter::fourcc('m', 'p', '4', 'v') : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  const int w = first.width + (first.width & 1), h = first.height + (first.height & 1);
  cv::VideoWriter writer(out, fourcc, fps, cv::Size(w, h));
  if (!writer.isOpened())
    cec::fail_input("cec env render", "--out", "a video OpenCV can write here (try .avi with MJPG)", out);
  auto put = [&](const Image& im) {
    cv::Mat f(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
    to_bgr(im).copyTo(f(cv::Rect(0, 0, im.width, im.height)));
    writer.write(f);
  };
  put(first);
  Oracle oracle;
  cec::core::Rng rng(cec::core::mix_seed(seed, 1));
  int t = 0;
  bool success = false;
  for (; t < steps && !env.done(); ++t) {
    const int64_t a = policy == "oracle" ? oracle.act(env) : rng.uniform_int(0, env.spec().action.num_actions - 1);
    success |= env.step(a).success;
    put(frame_of(env, scale, view));
  }
  writer.release();
  std::printf("wrote %s (%s, difficulty %g, seed %llu, %s policy, %d steps, %s)\n", out.c_str(), env.task().name.c_str(),
              env.difficulty(), static_cast<unsigned long long>(seed), policy.c_str(), t, success ? "success" : "no success");
  return 0;
}

int run_show(const std::vector<std::string>& argv) {
  const cec::core::Args args(argv);
  args.allow_only({"--difficulty", "--seed", "--config"});
  MazeEnv env(options_from(args, "cec env show"), "cec env show");
  env.reset({static_cast<uint64_t>(args.get_int("--seed", 0))});
  const Spec& s = env.spec();
  std::printf("task %s, %s %g, horizon %d steps, goal reward %g\n", s.task.c_str(), env.task().knob.c_str(),
              env.difficulty(), s.horizon, env.world().goal_reward);
  for (const auto& f : s.observations) {
    std::string shape;
    for (auto d : f.shape) shape += (shape.empty() ? "" : "x") + std::to_string(d);
    std::printf("observation %s: %s %s\n", f.key.c_str(), shape.c_str(), cec::core::dtype_name(f.dtype));
  }
  for (int i = 0; i < s.action.num_actions; ++i) std::printf("action %d: %s\n", i, s.action.names[i].c_str());
  std::printf("spawn (%.2f, %.2f) heading %.1f deg\n%s", env.pose().x, env.pose().y, env.pose().heading * 180 / M_PI,
              env.world().grid.str().c_str());
  return 0;
}

}  // namespace

CEC_COMMAND("env render", "write a picture or a video (oracle rollout) of a maze task",
            "cec env render TASK --out FILE.png|FILE.mp4|FILE.avi [--difficulty D] [--seed S]\n"
            "    [--view both|ego|map] [--scale K] [--policy oracle|random] [--steps N] [--fps F]\n"
            "    [--config FILE.yaml] [key=value ...]\n"
            "TASK: goal_maze | obstructed_goal_maze | watermaze | irreversible_path. D is the task's knob\n"
            "(room count, spawn radius in units, built-in difficulty); default: the paper's test level.\n"
            "A .png holds the first frame: the ego-centric view (scaled K times) beside the top-down map.\n"
            "A video (.mp4: mp4v codec, .avi: MJPG) holds a rollout of the shortest-path oracle (or random\n"
            "actions) for at most N steps (default: the horizon). key=value set MazeEnvOptions fields,\n"
            "e.g. observation=rgb+symbolic height=72 width=96 horizon=500 (docs/maze.md).",
            run_render);

CEC_COMMAND("env show", "print a maze task's spec and the text grid of one episode",
            "cec env show TASK [--difficulty D] [--seed S] [--config FILE.yaml] [key=value ...]\n"
            "Prints observation fields, actions, horizon, spawn and the entity/variation layers.",
            run_show);
