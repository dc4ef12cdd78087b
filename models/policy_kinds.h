// The choices of a policy's configuration that are names in a config file and enumerations in the
// code: the image encoder and the action head. The names (core::EnumNames) are parsed once, where a
// YAML or JSON file is read, and listed in the error of an unknown one.
#pragma once
#include <utility>
#include <vector>

#include "cec/core/enum_names.h"

namespace cec::models {

// The encoder of a policy's 3-D observation keys: "impala" (models/impala_cnn, maze RGB),
// "symbolic" (models/symbolic_encoder, the maze's symbolic view) or "manip" (models/
// resnet_spatial_softmax, ResNet-18 + spatial softmax per camera).
enum class EncoderKind { kImpala, kSymbolic, kManip };

// The action head: "categorical" (discrete actions) or "gmm" (continuous actions in [-1, 1]).
enum class HeadKind { kCategorical, kGmm };

}  // namespace cec::models

namespace cec::core {

template <>
struct EnumNames<models::EncoderKind> {
  static std::vector<std::pair<models::EncoderKind, const char*>> values() {
    return {{models::EncoderKind::kImpala, "impala"},
            {models::EncoderKind::kSymbolic, "symbolic"},
            {models::EncoderKind::kManip, "manip"}};
  }
};

template <>
struct EnumNames<models::HeadKind> {
  static std::vector<std::pair<models::HeadKind, const char*>> values() {
    return {{models::HeadKind::kCategorical, "categorical"}, {models::HeadKind::kGmm, "gmm"}};
  }
};

}  // namespace cec::core
