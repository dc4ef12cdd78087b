#include "readers.h"

#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include "cec/config/train_config_file.h"
#include "cec/eval/summary.h"
#include "cec/export/runner/policy_file.h"
#include "cec/io/episode_store.h"
#include "cec/io/robomimic.h"
#include "cec/train/checkpoint.h"
#include "fuzz_config_read.h"
#include "fuzz_util.h"
#include "models/cec_policy.h"

namespace cec::fuzz {

namespace {

std::string text_of(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

// summary.json of `cec report`: the strict flat-object parser, then the typed read of a summary.
std::string json(const uint8_t* data, size_t size) {
  const std::string text = text_of(data, size);
  std::string p = expect_clear_error("fuzz.json", [&] { (void)eval::parse_flat_json_object(text, "fuzz.json"); });
  if (!p.empty()) return p;
  const std::string file = fresh_dir() + "/summary.json";
  write_file(file, text);
  return expect_clear_error(file, [&] { (void)eval::read_summary(file); });
}

// A config file of a command: the first byte picks the command (fuzz_config_read.h).
std::string config_file(const uint8_t* data, size_t size) {
  if (size < 1) return "";
  const std::string file = fresh_dir() + "/config.yaml";
  write_file(file, data + 1, size - 1);
  return expect_clear_error(file, [&] { read_config(data[0] % kConfigKinds, file, {}); });
}

// key=value overrides (one per line) on a shipped config picked by the first byte.
std::string overrides(const uint8_t* data, size_t size) {
  struct Base {
    int kind;
    const char* file;
  };
  static const Base kBases[] = {
      {0, "scripts/configs/train_synthetic.yaml"}, {0, "scripts/configs/train_goal_maze_td.yaml"},
      {0, "scripts/configs/train_bc_rnn_lift.yaml"}, {0, "scripts/configs/train_dt_goal_maze_md.yaml"},
      {1, "scripts/configs/ppo_goal_maze_cpu.yaml"}, {2, "scripts/configs/eval_goal_maze_cpu.yaml"},
      {2, "scripts/configs/eval_lift.yaml"},
  };
  if (size < 1) return "";
  const Base& base = kBases[data[0] % (sizeof(kBases) / sizeof(kBases[0]))];
  std::vector<std::string> lines;
  std::istringstream in(text_of(data + 1, size - 1));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  const std::string file = source_dir() + "/" + base.file;
  return expect_clear_error(file, [&] { read_config(base.kind, file, lines); });
}

// One episode file of an episode store, read whole as the loader and `cec dataset` read it.
std::string episode_store(const uint8_t* data, size_t size) {
  const std::string dir = fresh_dir() + "/store";
  std::filesystem::create_directories(dir);
  write_file(dir + "/cec_episode_store", "cec_episode_store 1\n");
  write_file(dir + "/ep-00000000.h5", data, size);
  return expect_clear_error(dir, [&] {
    io::EpisodeReader reader(dir);
    for (int64_t i = 0; i < reader.size(); ++i) {
      const io::Episode e = reader.read(i);
      if (!e.obs.empty()) (void)reader.read_obs(i, e.obs.begin()->first, 0, 1);
    }
  });
}

// A RoboMimic file: filter keys and every demo with next_obs, as the resolver and baselines read it.
std::string robomimic(const uint8_t* data, size_t size) {
  const std::string file = fresh_dir() + "/demos.hdf5";
  write_file(file, data, size);
  return expect_clear_error(file, [&] {
    if (!io::is_robomimic_file(file)) return;
    io::RoboMimicReader reader(file);
    for (const std::string& key : reader.filter_keys()) (void)reader.filter(key);
    io::RoboMimicReadOptions options;
    options.next_obs = true;
    options.lowdim_float32 = true;
    for (const auto& demo : reader.demos()) (void)reader.read_demo(demo.name, {}, options);
  });
}

// A training checkpoint loaded into the synthetic config's policy and AdamW (`cec train --resume`),
// its weights alone (`cec eval`, `cec export`) and its digest (`cec checkpoint info`).
std::string checkpoint(const uint8_t* data, size_t size) {
  static const train::TrainConfig config =
      config::load_train_config(source_dir() + "/scripts/configs/train_synthetic.yaml", {});
  const std::string file = fresh_dir() + "/step_00000001.pt";
  write_file(file, data, size);
  models::CecPolicy policy(config.policy);
  torch::optim::AdamW optimizer(policy->parameters(), torch::optim::AdamWOptions(1e-3));
  std::string p = expect_clear_error(file, [&] { (void)train::load_checkpoint(file, *policy, &optimizer); });
  if (p.empty()) p = expect_clear_error(file, [&] { train::load_model_weights(file, *policy); });
  if (p.empty()) p = expect_clear_error(file, [&] { (void)train::digest_checkpoint(file); });
  return p;
}

// An exported policy as cec-run-policy reads it: load, spec, initial_state, one forward step on
// zero observations of the spec's shapes (the runner's own Stepper).
std::string policy(const uint8_t* data, size_t size) {
  const std::string file = fresh_dir() + "/policy.pt";
  write_file(file, data, size);
  return expect_clear_error(file, [&] {
    runner::LoadedPolicy p = runner::load_policy_file(file);
    torch::NoGradGuard no_grad;
    runner::Stepper stepper(p.module, p.spec, file);
    c10::Dict<std::string, torch::Tensor> obs;
    for (size_t i = 0; i < p.spec.keys.size(); ++i) {
      std::vector<int64_t> shape{1};
      shape.insert(shape.end(), p.spec.shapes[i].begin(), p.spec.shapes[i].end());
      obs.insert(p.spec.keys[i], torch::zeros(shape, p.spec.dtypes[i] == "uint8" ? torch::kUInt8 : torch::kFloat32));
    }
    (void)stepper.step(obs);
  });
}

using Reader = std::function<std::string(const uint8_t*, size_t)>;
const std::map<std::string, Reader>& readers() {
  static const std::map<std::string, Reader> m{
      {"json", json},           {"config", config_file}, {"overrides", overrides}, {"episode_store", episode_store},
      {"robomimic", robomimic}, {"checkpoint", checkpoint}, {"policy", policy},
  };
  return m;
}

}  // namespace

const std::vector<std::string>& reader_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, r] : readers()) n.push_back(name);
    return n;
  }();
  return names;
}

std::string feed(const std::string& name, const uint8_t* data, size_t size) {
  const auto it = readers().find(name);
  if (it == readers().end()) return "no reader named '" + name + "'";
  return it->second(data, size);
}

}  // namespace cec::fuzz
