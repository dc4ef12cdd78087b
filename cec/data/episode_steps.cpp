// Loading and preprocessing one episode's steps.
#include "cec/data/episode_steps.h"

#include <algorithm>

#include "cec/core/error.h"
#include "cec/core/non_finite.h"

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

io::ArraySpec preprocessed_spec(const io::ArraySpec& stored, bool robomimic, bool hwc_key) {
  io::ArraySpec out = stored;
  if (out.dtype == torch::kFloat64) out.dtype = torch::kFloat32;
  const bool image = stored.dtype == torch::kUInt8 && stored.shape.size() == 3;
  if (image && (robomimic || hwc_key)) out.shape = {stored.shape[2], stored.shape[0], stored.shape[1]};
  return out;
}

EpisodeSteps load_episode_steps(const curricula::SourceFile& file, const curricula::EpisodeRef& ref,
                                const ObsPreprocessing& prep) {
  EpisodeSteps out;
  out.length = ref.length;
  const std::string& path = file.path();
  if (ref.length <= 0) fail_input(path, ref.name, "an episode with at least one step", "length 0");
  if (const io::EpisodeReader* r = file.store()) {
    for (const auto& key : prep.keys) {
      torch::Tensor t = r->read_obs(ref.index, key);
      if (t.scalar_type() == torch::kFloat64) t = t.to(torch::kFloat32);
      if (contains(prep.hwc_keys, key)) {
        if (t.dim() != 4)
          fail_input(path, ref.name + " obs/" + key, "[T,H,W,C] (listed in hwc_keys)", io::shape_str(t.sizes().vec()));
        t = t.permute({0, 3, 1, 2}).contiguous();
      }
      check_steps(path, ref.name + " obs/" + key, t, ref.length);
      out.obs[key] = std::move(t);
    }
    torch::Tensor a = r->read_actions(ref.index);
    if (a.is_floating_point()) {
      a = a.to(torch::kFloat32);
      if (a.dim() == 1) a = a.unsqueeze(1);
    } else {
      a = a.to(torch::kInt64);
      if (a.dim() == 2 && a.size(1) == 1) a = a.squeeze(1);
    }
    check_steps(path, ref.name + " actions", a, ref.length);
    out.actions = std::move(a);
  } else {
    const io::RoboMimicReader* rm = file.robomimic();
    io::RoboMimicReadOptions o;
    o.image_chw = true;
    o.lowdim_float32 = false;  // converted here, so that float32 overflow is caught as inf
    std::lock_guard<std::mutex> lock(file.robomimic_mutex());
    for (const auto& key : prep.keys) {
      torch::Tensor t = rm->read_obs(ref.name, key, 0, -1, o);
      if (t.scalar_type() == torch::kFloat64) t = t.to(torch::kFloat32);
      check_steps(path, ref.name + " obs/" + key, t, ref.length);
      out.obs[key] = std::move(t);
    }
    torch::Tensor a = rm->read_actions(ref.name).to(torch::kFloat32);
    check_steps(path, ref.name + " actions", a, ref.length);
    out.actions = std::move(a);
  }
  return out;
}

}  // namespace cec::data
