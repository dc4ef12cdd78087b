// One episode as the loader holds it in memory: the configured observation keys, preprocessed
// (images uint8 CHW, low-dim float32), and the actions; loading validates what it reads.
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "curricula/episode_ref.h"
#include "curricula/source_file.h"

namespace cec::data {

struct EpisodeSteps {
  std::map<std::string, torch::Tensor> obs;  // key -> [T, ...]
  torch::Tensor actions;                     // [T] int64 (discrete) or [T, A] float32 (continuous)
  int64_t length = 0;                        // T: steps; the terminal observation is never loaded
  int64_t bytes() const;                     // memory held by the tensors
};

// How stored observations become loader observations.
struct ObsPreprocessing {
  std::vector<std::string> keys;      // observation keys to load (all must exist)
  std::vector<std::string> hwc_keys;  // episode-store keys stored [T,H,W,C], turned into [T,C,H,W]
};

// Per-step type an observation key has after preprocessing, from its stored type: float64 ->
// float32; RoboMimic uint8 [H,W,C] and store keys in hwc_keys -> [C,H,W]; anything else as stored.
// The one statement of the rule: preprocess_obs applies it to the arrays.
core::ArraySpec preprocessed_spec(const core::ArraySpec& stored, bool robomimic, bool hwc_key);

// One stored observation array as the loader holds it: float64 -> float32; images of a RoboMimic
// file and store keys in hwc_keys [T,H,W,C] -> [T,C,H,W]; then checked: `length` steps, finite.
// `what` names the array in errors ("demo_3 obs/agentview_image").
torch::Tensor preprocess_obs(torch::Tensor t, const curricula::SourceFile& file, const ObsPreprocessing& prep,
                             const std::string& key, const std::string& what, int64_t length);
// Stored actions as the loader holds them: floating -> float32 [T, A]; integer -> int64 [T]; checked.
torch::Tensor preprocess_actions(torch::Tensor a, const std::string& path, const std::string& what, int64_t length);

// Reads and preprocesses one episode. Steps are the T recorded (observation, action) pairs: an
// episode store's terminal_obs and RoboMimic's next_obs are not read. InputErrors name the file,
// the episode, the key, what was expected and what was found (missing key, wrong length,
// non-finite value, including float64 values that overflow float32).
EpisodeSteps load_episode_steps(const curricula::SourceFile& file, const curricula::EpisodeRef& ref,
                                const ObsPreprocessing& prep);
// Its two halves, for readers that want more of the episode (the baselines' rewards, next_obs):
// the stored arrays of `keys` and `parts` (an InputError for an episode of length 0), and the
// observations and actions of `stored` preprocessed and checked as above (moved out of `stored`).
io::EpisodeArrays read_episode(const curricula::SourceFile& file, const curricula::EpisodeRef& ref,
                               const std::vector<std::string>& keys, io::EpisodeParts parts = {});
EpisodeSteps preprocess_steps(const curricula::SourceFile& file, const curricula::EpisodeRef& ref,
                              const ObsPreprocessing& prep, io::EpisodeArrays& stored);

}  // namespace cec::data
