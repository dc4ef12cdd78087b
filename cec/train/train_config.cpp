// Training config: presets and cross-section checks.
#include "cec/train/train_config.h"

#include <filesystem>

#include "cec/core/error.h"

namespace cec::train {

std::string TrainConfig::run_dir() const { return (std::filesystem::path(runs_dir) / name).string(); }

TrainConfig TrainConfig::from_preset(const std::string& preset, const std::string& where) {
  TrainConfig c;
  c.preset = preset;
  if (preset.empty()) return c;
  c.train = TrainerOptions::preset(preset, where);
  if (preset == "maze") {
    c.policy = models::CecPolicyOptions::maze();
    c.data.loader.batch_size = 4;
  } else {
    c.policy = models::CecPolicyOptions::manip();
    c.data.loader.batch_size = 1;
  }
  c.data.loader.chunk_len = c.policy.txl().context_len();
  return c;
}

void validate(const TrainConfig& c, const std::string& where) {
  if (c.name.empty() || c.name.find('/') != std::string::npos || c.name == "." || c.name == "..")
    fail_input(where, "name", "a run name without '/'", "'" + c.name + "'");
  if (c.method != kCecMethod)
    fail_input(where, "method", "cec for a CEC training config (baselines are read by their own loader)",
               "'" + c.method + "'");
  validate(c.train, where);
  const int64_t context = c.policy.txl().context_len();
  const auto actions = c.policy.action_spec();
  if (c.source == DataSource::kLoader) {
    if (c.data.loader.chunk_len > context)
      fail_input(where, "data.loader.chunk_len", "at most policy.txl.context_len (" + std::to_string(context) + ")",
                 std::to_string(c.data.loader.chunk_len));
    return;
  }
  const auto& s = c.synthetic;
  validate(s, where);
  if (s.chunk_len > context)
    fail_input(where, "synthetic.chunk_len", "at most policy.txl.context_len (" + std::to_string(context) + ")",
               std::to_string(s.chunk_len));
  if (actions.discrete && (s.action_dim != 0 || s.num_actions != actions.n_actions))
    fail_input(where, "synthetic.num_actions",
               "the policy's " + std::to_string(actions.n_actions) + " discrete actions (and action_dim 0)",
               std::to_string(s.num_actions) + " (action_dim " + std::to_string(s.action_dim) + ")");
  if (!actions.discrete && s.action_dim != actions.action_dim)
    fail_input(where, "synthetic.action_dim", "the policy's action_dim " + std::to_string(actions.action_dim),
               std::to_string(s.action_dim));
  // Every policy key must be one the synthetic source produces, with its shape and dtype.
  for (const auto& k : c.policy.observations()) {
    const bool low = k.key == s.obs_key && k.shape == std::vector<int64_t>{s.obs_dim} && k.dtype == core::DType::kFloat32;
    const bool img = !s.image_key.empty() && k.key == s.image_key &&
                     k.shape == std::vector<int64_t>{s.image_channels, s.image_height, s.image_width} &&
                     k.dtype == core::DType::kUInt8;
    if (!low && !img)
      fail_input(where, "policy.observations['" + k.key + "']",
                 "a key the synthetic source produces: '" + s.obs_key + "' [" + std::to_string(s.obs_dim) +
                     "] float32" +
                     (s.image_key.empty() ? std::string()
                                          : " or '" + s.image_key + "' [" + std::to_string(s.image_channels) + ", " +
                                                std::to_string(s.image_height) + ", " +
                                                std::to_string(s.image_width) + "] uint8"),
                 "a different key, shape or dtype");
  }
}

}  // namespace cec::train
