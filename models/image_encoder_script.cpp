// One TorchScript method per image encoder: the dispatch on the encoder kind.
#include "models/image_encoder_script.h"

namespace cec::models {

void image_encoder_script(script::Writer& W, const std::string& name, const std::string& path, const core::ObsSpec& key,
                          const ImageEncoderSpec& e) {
  const auto& s = key.shape;
  const char* file = e.kind == EncoderKind::kImpala ? "impala_cnn" : e.kind == EncoderKind::kSymbolic ? "symbolic_encoder" : "resnet_spatial_softmax";
  W.line(0, "def " + name + "(self, x: Tensor) -> Tensor:");
  W.line(1, "# obs[" + script::py_str(key.key) + "] [B, " + std::to_string(s[0]) + ", " + std::to_string(s[1]) + ", " +
                std::to_string(s[2]) + "] -> features [B, F] (models/" + file + ")");
  const bool uint8 = key.dtype == core::DType::kUInt8;
  if (e.kind == EncoderKind::kImpala) {
    auto o = e.impala;
    impala_cnn_script(W, o.in_shape(s), path, uint8);
  } else if (e.kind == EncoderKind::kSymbolic) {
    auto o = e.symbolic;
    symbolic_encoder_script(W, o.in_shape(s), path);
  } else {
    auto o = e.camera;
    resnet_spatial_softmax_script(W, o.in_shape(s), path, uint8);
  }
  W.blank();
}

}  // namespace cec::models
