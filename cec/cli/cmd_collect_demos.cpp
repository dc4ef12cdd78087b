// `cec collect demos TASK --out FILE.hdf5`: the six scripted operators of envs/manip play Lift or
// Can and their successful demonstrations are written as a multi-human style RoboMimic file.
#include <torch/torch.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "cec/cli/command.h"
#include "cec/core/error.h"
#include "cec/core/json.h"
#include "cec/core/progress.h"
#include "cec/core/rng.h"
#include "cec/io/robomimic.h"
#include "envs/manip/demo_recorder.h"

namespace {

using namespace cec::envs::manip;

const char* kCollectDemosHelp =
    "usage: cec collect demos TASK --out FILE.hdf5 [--n 300] [--images] [--seed 0]\n"
    "                         [--max-steps 500] [--valid-fraction 0.1]\n"
    "  TASK            lift or can\n"
    "  --out           RoboMimic HDF5 file to write (appears only when complete)\n"
    "  --n             number of successful demos, a multiple of 6 (50 per operator for 300)\n"
    "  --images        also store agentview_image and robot0_eye_in_hand_image (84x84x3 uint8)\n"
    "  --seed          seed of every placement and operator decision\n"
    "  --max-steps     attempts longer than this are discarded\n"
    "  --valid-fraction  share of demos in the `valid` split (the rest is `train`)\n"
    "Filter keys: worse, okay, better, worse_okay, okay_better, worse_better, one per operator\n"
    "(worse_operator_1 ... better_operator_2), train, valid and <key>_train / <key>_valid.\n";

std::string env_args_json(Task task, bool images) {
  cec::core::JsonLine controller;
  controller.add("type", "OSC_POSE").add("input_max", 1).add("input_min", -1);
  controller.add_raw("output_max", "[0.05,0.05,0.05,0.5,0.5,0.5]");
  controller.add_raw("output_min", "[-0.05,-0.05,-0.05,-0.5,-0.5,-0.5]");
  controller.add("kp", 150).add("damping_ratio", 1).add("control_delta", true);
  controller.add("uncouple_pos_ori", true);
  cec::core::JsonLine kwargs;
  kwargs.add("has_renderer", false).add("has_offscreen_renderer", images);
  kwargs.add("ignore_done", true).add("use_object_obs", true).add("use_camera_obs", images);
  kwargs.add("control_freq", 20).add_raw("controller_configs", controller.str());
  kwargs.add_raw("robots", "[\"Panda\"]").add("camera_depths", false);
  kwargs.add("camera_heights", 84).add("camera_widths", 84).add("reward_shaping", false);
  kwargs.add_raw("camera_names", "[\"agentview\",\"robot0_eye_in_hand\"]");
  cec::core::JsonLine args;
  args.add("env_name", robosuite_env_name(task)).add("env_version", "cec-manip-1");
  args.add("type", 1).add_raw("env_kwargs", kwargs.str());
  return args.str();
}

torch::Tensor low_dim_tensor(const std::vector<ManipObs>& obs, size_t begin, size_t n,
                             const std::string& key) {
  const int64_t d = static_cast<int64_t>(obs[begin].low_dim.at(key).size());
  torch::Tensor t = torch::empty({static_cast<int64_t>(n), d}, torch::kFloat64);
  double* p = t.data_ptr<double>();
  for (size_t i = 0; i < n; ++i) {
    const auto& v = obs[begin + i].low_dim.at(key);
    std::copy(v.begin(), v.end(), p + i * d);
  }
  return t;
}

torch::Tensor image_tensor(const std::vector<ManipObs>& obs, size_t begin, size_t n,
                           const std::string& key) {
  const int64_t s = obs[begin].image_size;
  torch::Tensor t = torch::empty({static_cast<int64_t>(n), s, s, 3}, torch::kUInt8);
  uint8_t* p = t.data_ptr<uint8_t>();
  for (size_t i = 0; i < n; ++i) {
    const auto& v = obs[begin + i].images.at(key);
    std::copy(v.begin(), v.end(), p + i * s * s * 3);
  }
  return t;
}

cec::io::RoboMimicDemo to_robomimic(const DemoRecord& rec, const std::string& model_xml) {
  const size_t n = rec.size();
  cec::io::RoboMimicDemo demo;
  for (const auto& [key, _] : rec.obs[0].low_dim) {
    demo.obs[key] = low_dim_tensor(rec.obs, 0, n, key);
    demo.next_obs[key] = low_dim_tensor(rec.obs, 1, n, key);
  }
  for (const auto& [key, _] : rec.obs[0].images) {
    demo.obs[key] = image_tensor(rec.obs, 0, n, key);
    demo.next_obs[key] = image_tensor(rec.obs, 1, n, key);
  }
  demo.actions = torch::empty({static_cast<int64_t>(n), 7}, torch::kFloat64);
  demo.rewards = torch::empty({static_cast<int64_t>(n)}, torch::kFloat64);
  demo.dones = torch::empty({static_cast<int64_t>(n)}, torch::kInt64);
  const int64_t d = static_cast<int64_t>(rec.states[0].size());
  demo.states = torch::empty({static_cast<int64_t>(n), d}, torch::kFloat64);
  for (size_t i = 0; i < n; ++i) {
    std::copy(rec.actions[i].begin(), rec.actions[i].end(), demo.actions.data_ptr<double>() + i * 7);
    demo.rewards.data_ptr<double>()[i] = rec.rewards[i];
    demo.dones.data_ptr<int64_t>()[i] = rec.dones[i];
    std::copy(rec.states[i].begin(), rec.states[i].end(), demo.states.data_ptr<double>() + i * d);
  }
  demo.model_file = model_xml;
  return demo;
}

std::vector<std::string> intersect(const std::vector<std::string>& a,
                                   const std::vector<std::string>& keep) {
  std::vector<std::string> out;
  for (const auto& x : a)
    if (std::find(keep.begin(), keep.end(), x) != keep.end()) out.push_back(x);
  return out;
}

int run_collect_demos(const std::vector<std::string>& argv) {
  const cec::core::Args args(argv, {"--images"});
  args.allow_only({"--out", "--n", "--images", "--seed", "--max-steps", "--valid-fraction"});
  const Task task = task_from_name(args.positional(0, "TASK"), "cec collect demos");
  const std::string out = args.get("--out");
  if (out.empty()) cec::fail_input("cec collect demos", "--out", "an output .hdf5 path", "nothing");
  const int64_t total = args.get_int("--n", 300);
  if (total <= 0 || total % 6 != 0)
    cec::fail_input("cec collect demos", "--n", "a positive multiple of 6", std::to_string(total));
  const int max_steps = static_cast<int>(args.get_int("--max-steps", 500));
  if (max_steps <= 0)
    cec::fail_input("cec collect demos", "--max-steps", "> 0", std::to_string(max_steps));
  const double valid_fraction = args.get_double("--valid-fraction", 0.1);
  if (!(valid_fraction >= 0.0 && valid_fraction < 1.0))
    cec::fail_input("cec collect demos", "--valid-fraction", "a number in [0, 1)",
                    std::to_string(valid_fraction));
  const uint64_t seed = static_cast<uint64_t>(args.get_int("--seed", 0));
  const bool images = args.has("--images");

  ManipEnvOptions eo;
  eo.task = task;
  eo.cameras = images;
  eo.horizon = max_steps;
  ManipEnv env(eo);
  cec::io::RoboMimicWriter writer(out, env_args_json(task, images));
  const auto operators = standard_operators();
  const int64_t per_operator = total / 6;
  std::map<std::string, std::vector<std::string>> keys;
  std::vector<std::string> all;
  cec::core::Progress progress("collect demos " + task_name(task), total, "demos");
  int64_t attempts = 0, implausible = 0;
  constexpr int kMinDemoSteps = 10;
  for (size_t o = 0; o < operators.size(); ++o) {
    const auto& op = operators[o];
    int64_t kept = 0, tries = 0;
    while (kept < per_operator) {
      // Scripted operators succeed far more often than 1 in 50; a wall means a broken task.
      if (tries >= 50 * per_operator + 50)
        throw cec::Error("cec collect demos: operator " + op.name + " succeeded only " +
                         std::to_string(kept) + " times in " + std::to_string(tries) + " attempts");
      cec::core::Rng rng(cec::core::mix_seed(seed, o * 1000003 + static_cast<uint64_t>(tries)));
      ++tries;
      const DemoRecord rec = record_demo(env, op, rng, max_steps);
      if (!rec.success) continue;
      // No operator can reach, grasp and lift in fewer steps: such a "success" is the env's fault
      // (as the Lift reset glitch was, docs/manipulation.md) and must not enter the file.
      if (static_cast<int>(rec.size()) < kMinDemoSteps) {
        ++implausible;
        continue;
      }
      const std::string name = writer.add_demo(to_robomimic(rec, env.model_xml()));
      keys[op.name].push_back(name);
      keys[op.skill].push_back(name);
      all.push_back(name);
      ++kept;
      progress.update(static_cast<int64_t>(all.size()), op.name);
    }
    attempts += tries;
  }
  progress.finish();
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
           {"worse", "okay"}, {"okay", "better"}, {"worse", "better"}}) {
    auto& pair = keys[a + "_" + b];
    pair = keys[a];
    pair.insert(pair.end(), keys[b].begin(), keys[b].end());
  }
  // One random train/valid split of all demos; every key is split along it.
  std::vector<std::string> shuffled = all;
  cec::core::Rng split_rng(cec::core::mix_seed(seed, 0x5eed));
  std::shuffle(shuffled.begin(), shuffled.end(), split_rng.engine());
  const size_t n_valid = static_cast<size_t>(std::lround(valid_fraction * shuffled.size()));
  const std::vector<std::string> valid(shuffled.begin(), shuffled.begin() + n_valid);
  const std::vector<std::string> train(shuffled.begin() + n_valid, shuffled.end());
  auto add_key = [&](const std::string& key, const std::vector<std::string>& demos) {
    if (!demos.empty()) writer.add_filter_key(key, demos);
  };
  for (const auto& [key, demos] : keys) {
    add_key(key, demos);
    add_key(key + "_train", intersect(demos, train));
    add_key(key + "_valid", intersect(demos, valid));
  }
  add_key("train", intersect(all, train));
  add_key("valid", intersect(all, valid));
  writer.close();
  cec::core::JsonLine j;
  j.add("command", "collect demos").add("task", task_name(task)).add("out", out);
  j.add("demos", static_cast<int64_t>(all.size())).add("attempts", attempts);
  j.add("rejected_too_short", implausible).add("images", images);
  j.add("seed", static_cast<int64_t>(seed));
  std::printf("%s\n", j.str().c_str());
  return 0;
}

}  // namespace

CEC_COMMAND("collect demos", "scripted multi-operator demos of Lift or Can as a RoboMimic file",
            kCollectDemosHelp, run_collect_demos);
