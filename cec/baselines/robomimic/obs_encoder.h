// The observation encoder of the RoboMimic baselines (BC-RNN, BCQ, CQL) and the network plumbing
// they share: the obs-conditioned MLP every one of their networks is, target-network updates and
// the checkpoint entries of networks, optimisers and scalars.
#pragma once
#include <torch/torch.h>

#include <string>
#include <vector>

#include "cec/baselines/trajectory.h"
#include "cec/core/rng.h"
#include "models/low_dim.h"
#include "models/obs_spec.h"
#include "models/resnet_spatial_softmax.h"

namespace cec::baselines::robomimic {

// Lift's low-dim observation keys (robomimic's low-dim setting): robot0_eef_pos (3),
// robot0_eef_quat (4), robot0_gripper_qpos (2), object (10; Can's object state is 14-D).
std::vector<core::ObsSpec> lift_low_dim_observations();

// Which observation goes where: every 3-D key (camera, uint8 CHW) gets its own ResNet-18 +
// spatial-softmax core built from `camera` (its in_shape is the key's shape); every 1-D key is
// concatenated raw. Features: cameras first (sorted by key), then the low-dim keys (sorted).
struct RoboObsEncoderOptions {
  std::vector<core::ObsSpec> observations = lift_low_dim_observations();
  models::ResNetSpatialSoftmaxOptions camera;

  template <class V>
  void fields(V& v) {
    v("observations", observations);
    v("camera", camera);
  }
};

// InputError naming `where` and the key for an empty list, duplicate or empty key names, shapes
// that are neither [D] nor [C, H, W], non-positive sizes, or a dtype other than uint8 / float32.
void validate(const RoboObsEncoderOptions& options, const std::string& where);

// The option checks of the methods' validate(): cec::InputError naming `where` and `key` unless
// value >= min (integers) or value is finite and in [min, max] ((min, max] when min_open).
void require_int(const std::string& where, const std::string& key, int64_t value, int64_t min);
void require_real(const std::string& where, const std::string& key, double value, double min, double max,
                  bool min_open);
// Layer widths: every entry >= 1 (an empty list is allowed: a single linear layer).
void require_widths(const std::string& where, const std::string& key, const std::vector<int64_t>& widths);

class RoboObsEncoderImpl : public torch::nn::Module {
 public:
  explicit RoboObsEncoderImpl(const RoboObsEncoderOptions& options);

  // obs: key -> [N..., per-key shape] (the same leading dims for every key; extra keys are
  // ignored) -> [N..., out_dim()] float32. Cameras crop at random from rng in training mode (rng
  // is then required when there is a camera) and at the centre in eval mode.
  torch::Tensor forward(const ObsMap& obs, core::Rng* rng);

  int64_t out_dim() const { return out_dim_; }
  const RoboObsEncoderOptions& options() const { return options_; }

 private:
  RoboObsEncoderOptions options_;
  std::vector<std::string> camera_keys_;
  std::vector<models::ResNetSpatialSoftmax> cameras_;
  models::LowDimConcat low_dim_{nullptr};
  int64_t out_dim_ = 0;
};
TORCH_MODULE(RoboObsEncoder);

// A robomimic MIMO_MLP: its own observation encoder, the features concatenated with an extra input
// (an action, a latent; none when extra_dim is 0), ReLU layers of widths `hidden` (may be empty:
// one linear layer) and a linear output. PyTorch's default Linear initialisation, as robomimic.
class ObsMlpImpl : public torch::nn::Module {
 public:
  ObsMlpImpl(const RoboObsEncoderOptions& encoder, int64_t extra_dim, std::vector<int64_t> hidden, int64_t out_dim);

  // obs key -> [N, ...], extra [N, extra_dim] (undefined when extra_dim is 0) -> [N, out_dim].
  torch::Tensor forward(const ObsMap& obs, const torch::Tensor& extra, core::Rng* rng);

  // In order, the last one is the output layer (custom initialisations, hand-set test weights).
  const std::vector<torch::nn::Linear>& linears() const { return linears_; }
  int64_t extra_dim() const { return extra_dim_; }
  int64_t out_dim() const { return out_dim_; }

 private:
  RoboObsEncoder encoder_{nullptr};
  std::vector<torch::nn::Linear> linears_;
  int64_t extra_dim_ = 0;
  int64_t out_dim_ = 0;
};
TORCH_MODULE(ObsMlp);

// Every observation of obs_n [N, ...] repeated `times` times in place: row n * times + j is
// observation n (robomimic's repeat_and_stack_observation), to score `times` actions per state.
ObsMap repeat_rows(const ObsMap& obs_n, int64_t times);

// target <- tau * source + (1 - tau) * target over the parameters (robomimic's soft_update).
void soft_update(torch::nn::Module& target, const torch::nn::Module& source, double tau);
// Parameters and buffers copied from source (same architecture): target networks at the start
// and the evaluation policies' snapshots of the trained networks.
void hard_copy(torch::nn::Module& target, const torch::nn::Module& source);

// Checkpoint entries. The readers fail with cec::Error naming `name` (and the parameter) when the
// entry is missing or does not match the configured network (names, shapes, dtypes).
void write_module(torch::serialize::OutputArchive& archive, const std::string& name, const torch::nn::Module& module);
void read_module(torch::serialize::InputArchive& archive, const std::string& name, torch::nn::Module& module);
void write_optimizer(torch::serialize::OutputArchive& archive, const std::string& name,
                     const torch::optim::Optimizer& optimizer);
void read_optimizer(torch::serialize::InputArchive& archive, const std::string& name, torch::optim::Optimizer& optimizer);
// A tensor entry (e.g. a log-temperature) read into `into` in place (same shape and dtype).
void read_tensor(torch::serialize::InputArchive& archive, const std::string& name, torch::Tensor& into);

// Throws cec::Error("<where>: non-finite <name>") unless every value of loss is finite; called
// before the optimiser step a loss drives.
void check_finite(const torch::Tensor& loss, const std::string& name, const std::string& where);

}  // namespace cec::baselines::robomimic
