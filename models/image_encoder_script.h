// The image encoders of models/ as one TorchScript method each (the CEC policy's and the
// baselines' exports): the method's head, then the chosen encoder's own emitter (impala_cnn_script,
// symbolic_encoder_script or resnet_spatial_softmax_script, beside each module's forward()).
#pragma once
#include <string>

#include "models/impala_cnn.h"
#include "models/obs_spec.h"
#include "models/resnet_spatial_softmax.h"
#include "models/policy_kinds.h"
#include "models/script_writer.h"
#include "models/symbolic_encoder.h"

namespace cec::models {

// Which encoder and its options (the in_shape of each is taken from the observation key).
struct ImageEncoderSpec {
  // kImpala (models/impala_cnn), kSymbolic (models/symbolic_encoder) or kManip
  // (models/resnet_spatial_softmax, from `camera`).
  EncoderKind kind = EncoderKind::kImpala;
  ImpalaCnnOptions impala;
  SymbolicEncoderOptions symbolic;
  ResNetSpatialSoftmaxOptions camera;
};

// `def <name>(self, x: Tensor) -> Tensor`: obs[key] [B, C, H, W] (uint8 or float, as the key's
// dtype) -> features [B, F] in eval mode (centre crop, BatchNorm running statistics); the
// encoder's weights under `path`.
void image_encoder_script(script::Writer& W, const std::string& name, const std::string& path, const core::ObsSpec& key,
                          const ImageEncoderSpec& encoder);

}  // namespace cec::models
