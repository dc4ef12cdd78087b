// Shared pieces of the export tests: small policy options of both presets (sizes where the
// native one-step path is fp32 too), random observations, temporary folders.
#pragma once
#include <torch/script.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "models/cec_policy.h"

namespace cec::export_test {

namespace fs = std::filesystem;
using models::CecPolicy;
using models::CecPolicyOptions;
using models::ObsMap;
using Dict = c10::Dict<std::string, torch::Tensor>;

// Sizes chosen so that the native one-step path (act/step) runs in fp32 too: its fp16 weight
// kernels only take input widths that are multiples of 16 (hidden 20, pointwise 60 are not).
inline void small_txl(CecPolicyOptions& o) {
  o.txl().hidden(20).layers(2).heads(4).pointwise_ratio(3).context_len(8).memory_size(40).n_rel_basis(5);
}

inline CecPolicyOptions small_maze(const std::string& encoder) {
  CecPolicyOptions o;
  if (encoder == "symbolic") {
    o.observations({{"symbolic", {4, 9, 9}, cec::core::DType::kUInt8}}).encoder(cec::models::EncoderKind::kSymbolic);
    o.symbolic().channels({8, 8}).out_dim(24);
  } else {
    o.observations({{"rgb", {3, 20, 24}, cec::core::DType::kUInt8}}).encoder(cec::models::EncoderKind::kImpala);
    o.impala().channels({4, 8}).out_dim(24);
  }
  small_txl(o);
  o.categorical().hidden(16).last_layer_gain(1.0);
  return o;
}

// One small camera (crop 20 of 24), the robomimic low-dim keys, GMM head.
inline CecPolicyOptions small_manip(const std::string& norm, int cameras = 1, int64_t side = 24, int64_t crop = 20) {
  CecPolicyOptions o = CecPolicyOptions::manip();
  std::vector<cec::core::ObsSpec> obs;
  if (cameras >= 1) obs.push_back({"agentview_image", {3, side, side}, cec::core::DType::kUInt8});
  if (cameras >= 2) obs.push_back({"robot0_eye_in_hand_image", {3, side, side}, cec::core::DType::kUInt8});
  obs.push_back({"robot0_eef_pos", {3}, cec::core::DType::kFloat32});
  obs.push_back({"robot0_eef_quat", {4}, cec::core::DType::kFloat32});
  obs.push_back({"robot0_gripper_qpos", {2}, cec::core::DType::kFloat32});
  o.observations(obs);
  o.camera().crop_height(crop).crop_width(crop).feature_dim(16).spatial_softmax().keypoints(8);
  o.camera().resnet().norm(norm);
  small_txl(o);
  o.gmm().hidden(16).modes(3).mean_last_layer_gain(1.0);
  return o;
}

// Random BatchNorm statistics and affine parameters, so the export's eval-mode norms are tested
// against something other than the identity.
inline void randomise_norms(CecPolicy& policy) {
  torch::NoGradGuard no_grad;
  for (auto& b : policy->named_buffers()) {
    if (b.key().find("running_mean") != std::string::npos) b.value().uniform_(-0.2, 0.2);
    if (b.key().find("running_var") != std::string::npos) b.value().uniform_(0.5, 1.5);
  }
  for (auto& p : policy->named_parameters())
    if (p.key().find("bn") != std::string::npos) p.value().uniform_(0.5, 1.5);
}

// An untrained categorical head starts near uniform (last-layer gain 0.01), so argmax near-ties
// would make most actions incomparable; a trained head's logits differ by O(1): scale the last
// layer up to that.
inline void spread_logits(CecPolicy& policy) {
  torch::NoGradGuard no_grad;
  std::string last;
  for (auto& p : policy->named_parameters())
    if (p.key().rfind("head.mlp.", 0) == 0 && p.key().find(".weight") != std::string::npos) last = p.key();
  if (!last.empty()) policy->named_parameters()[last].mul_(100.0);
}

inline ObsMap random_obs(const CecPolicy& policy, int64_t B) {
  ObsMap obs;
  for (const auto& k : policy->observation_spec()) {
    std::vector<int64_t> shape{B};
    shape.insert(shape.end(), k.shape.begin(), k.shape.end());
    obs[k.key] = k.dtype == cec::core::DType::kUInt8 ? torch::randint(0, 256, shape, torch::kUInt8) : torch::randn(shape);
  }
  return obs;
}

inline Dict to_dict(const ObsMap& obs) {
  Dict d;
  for (const auto& [k, v] : obs) d.insert(k, v);
  return d;
}

inline fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cec_export_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace cec::export_test
