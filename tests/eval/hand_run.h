// A hand-made CEC run folder for the evaluation tests: the tiny symbolic maze policy's config.yaml
// and checkpoints of it with weights drawn from a given seed (no training), plus a reader of one
// number of a summary.json. Shared by the tests of `cec eval` (tests/eval, tests/dist).
#pragma once
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "cec/train/checkpoint.h"
#include "models/cec_policy.h"

namespace cec::test {

inline models::CecPolicyOptions tiny_maze_policy() {
  models::CecPolicyOptions o = models::CecPolicyOptions::maze();
  o.observations({cec::core::ObsSpec{"symbolic", {4, 9, 9}, cec::core::DType::kUInt8}}).encoder(cec::models::EncoderKind::kSymbolic);
  o.symbolic().channels({4}).out_dim(16);
  o.txl().hidden(16).layers(1).heads(2).context_len(8).memory_size(16);
  o.categorical().hidden(16).last_layer_gain(1.0);
  return o;
}

// The same policy as the run folder's config.yaml says it (what `cec eval` rebuilds).
inline const char* kHandRunConfig = R"(name: hand
policy:
  observations:
    - {key: symbolic, shape: [4, 9, 9], dtype: uint8}
  encoder: symbolic
  symbolic: {channels: [4], out_dim: 16}
  txl: {hidden: 16, layers: 1, heads: 2, context_len: 8, memory_size: 16}
  categorical: {hidden: 16, last_layer_gain: 1.0}
)";

// Writes run/config.yaml (once) and run/checkpoints/step_<step>.pt with weights from `seed`.
inline void write_hand_checkpoint(const std::string& run, int64_t step, uint64_t seed) {
  std::filesystem::create_directories(run + "/checkpoints");
  if (!std::filesystem::exists(run + "/config.yaml")) std::ofstream(run + "/config.yaml") << kHandRunConfig;
  torch::manual_seed(seed);
  models::CecPolicy p(tiny_maze_policy());
  torch::optim::AdamW opt(p->parameters());
  train::CheckpointMeta meta;
  meta.step = meta.schedule_step = step;
  meta.torch_rng_state = torch::zeros({1}, torch::kUInt8);
  train::save_checkpoint(train::checkpoint_path(run + "/checkpoints", step), *p, opt, meta);
}

inline double json_number(const std::string& json, const std::string& key) {
  std::smatch m;
  REQUIRE(std::regex_search(json, m, std::regex("\"" + key + "\": ?(-?[0-9.eE+-]+)")));
  return std::stod(m[1]);
}

}  // namespace cec::test
