// Loading and preprocessing one episode's steps.
#include "cec/data/episode_steps.h"

#include <algorithm>

#include "cec/core/error.h"
#include "cec/core/non_finite.h"
#include "cec/core/torch_dtype.h"

namespace cec::data {

namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

void check_steps(const std::string& path, const std::string& what, const torch::Tensor& t, int64_t length) {
  if (!t.defined() || t.dim() == 0 || t.size(0) != length)
    fail_input(path, what, std::to_string(length) + " steps (the episode length)",
               t.defined() && t.dim() > 0 ? std::to_string(t.size(0)) + " steps" : "no time axis");
  if (const core::NonFinite bad = core::first_non_finite(t))
    fail_input(path, what, "finite values", std::string(bad.nan ? "NaN" : "inf") + " at step " + std::to_string(bad.step));
}

}  // namespace

int64_t EpisodeSteps::bytes() const {
  int64_t b = actions.defined() ? actions.nbytes() : 0;
  for (const auto& [k, t] : obs) b += t.nbytes();
  return b;
}

core::ArraySpec preprocessed_spec(const core::ArraySpec& stored, bool robomimic, bool hwc_key) {
  core::ArraySpec out = stored;
  if (out.dtype == core::DType::kFloat64) out.dtype = core::DType::kFloat32;
  const bool image = stored.dtype == core::DType::kUInt8 && stored.shape.size() == 3;
  if (image && (robomimic || hwc_key)) out.shape = {stored.shape[2], stored.shape[0], stored.shape[1]};
  return out;
}

torch::Tensor preprocess_obs(torch::Tensor t, const curricula::SourceFile& file, const ObsPreprocessing& prep,
                             const std::string& key, const std::string& what, int64_t length) {
  const std::string& path = file.path();
  const bool hwc = contains(prep.hwc_keys, key);
  if (hwc && !(t.defined() && t.dim() == 4 && t.scalar_type() == torch::kUInt8))
    fail_input(path, what, "uint8 [T,H,W,C] (listed in hwc_keys)", core::tensor_desc(t));
  if (t.defined() && t.dim() >= 1) {
    // The one rule, stated by preprocessed_spec: what the stored type becomes.
    const core::ArraySpec stored{core::dtype_of(t, path + " " + what), std::vector<int64_t>(t.sizes().begin() + 1, t.sizes().end())};
    const core::ArraySpec want = preprocessed_spec(stored, file.is_robomimic(), hwc);
    if (want.dtype != stored.dtype) t = t.to(core::to_torch(want.dtype));
    if (want.shape != stored.shape) t = t.permute({0, 3, 1, 2}).contiguous();  // [T,H,W,C] -> [T,C,H,W]
  }
  check_steps(path, what, t, length);
  return t;
}

torch::Tensor preprocess_actions(torch::Tensor a, const std::string& path, const std::string& what, int64_t length) {
  if (a.is_floating_point()) {
    a = a.to(torch::kFloat32);
    if (a.dim() == 1) a = a.unsqueeze(1);
  } else {
    a = a.to(torch::kInt64);
    if (a.dim() == 2 && a.size(1) == 1) a = a.squeeze(1);
  }
  check_steps(path, what, a, length);
  return a;
}

EpisodeSteps load_episode_steps(const curricula::SourceFile& file, const curricula::EpisodeRef& ref,
                                const ObsPreprocessing& prep) {
  io::EpisodeArrays stored = read_episode(file, ref, prep.keys);
  return preprocess_steps(file, ref, prep, stored);
}

io::EpisodeArrays read_episode(const curricula::SourceFile& file, const curricula::EpisodeRef& ref,
                               const std::vector<std::string>& keys, io::EpisodeParts parts) {
  if (ref.length <= 0) fail_input(file.path(), ref.name, "an episode with at least one step", "length 0");
  return file.source().read(ref.index, keys, parts);
}

EpisodeSteps preprocess_steps(const curricula::SourceFile& file, const curricula::EpisodeRef& ref,
                              const ObsPreprocessing& prep, io::EpisodeArrays& stored) {
  EpisodeSteps out;
  out.length = ref.length;
  for (const auto& key : prep.keys)
    out.obs[key] = preprocess_obs(std::move(stored.obs.at(key)), file, prep, key, ref.name + " obs/" + key, ref.length);
  out.actions = preprocess_actions(std::move(stored.actions), file.path(), ref.name + " actions", ref.length);
  return out;
}

}  // namespace cec::data
