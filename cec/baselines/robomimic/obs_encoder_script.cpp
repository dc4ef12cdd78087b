// TorchScript source of RoboObsEncoder and ObsMlp (obs_encoder.cpp) in eval mode.
#include "cec/baselines/robomimic/robomimic_script.h"

#include <algorithm>

#include "cec/core/error.h"

namespace cec::baselines::robomimic {

using namespace exporting::script;

void obs_encoder_methods(Writer& W, const std::string& name, const std::string& path,
                         const RoboObsEncoderOptions& options) {
  std::vector<core::ObsSpec> cameras, low_dim;
  for (const auto& k : options.observations) (k.is_image() ? cameras : low_dim).push_back(k);
  auto by_key = [](const core::ObsSpec& a, const core::ObsSpec& b) { return a.key < b.key; };
  std::sort(cameras.begin(), cameras.end(), by_key);
  std::sort(low_dim.begin(), low_dim.end(), by_key);
  ImageEncoderSpec enc;
  enc.kind = models::EncoderKind::kManip;
  enc.camera = options.camera;
  for (size_t c = 0; c < cameras.size(); ++c)
    image_encoder_method(W, name + "_camera" + std::to_string(c), path + ".camera_" + cameras[c].key, cameras[c], enc);
  W.line(0, "def " + name + "(self, obs: Dict[str, Tensor]) -> Tensor:");
  W.line(1, "# obs_encoder.cpp RoboObsEncoder: cameras (sorted keys), then the low-dim keys (sorted), float32.");
  W.line(1, "feats: List[Tensor] = []");
  for (size_t c = 0; c < cameras.size(); ++c)
    W.line(1, "feats.append(self." + name + "_camera" + std::to_string(c) + "(obs[" + py_str(cameras[c].key) + "]))");
  for (const auto& k : low_dim) W.line(1, "feats.append(obs[" + py_str(k.key) + "].to(" + code(kFloat32) + "))");
  W.line(1, "return torch.cat(feats, -1)");
  W.blank();
}

void obs_mlp_lines(Writer& W, int ind, const std::string& out, const std::string& in, const std::string& path) {
  size_t count = 0;
  while (W.has(path + ".linear" + std::to_string(count) + ".weight")) ++count;
  check(count > 0, "obs_mlp_lines: no ObsMlp layers at '" + path + "'");
  linears(W, ind, out, in, path, count);
}

}  // namespace cec::baselines::robomimic
