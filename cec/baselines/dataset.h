// The baselines' training data: every episode of a resolved curriculum (maze episode stores, or
// RoboMimic HDF5 files - the real MH layout and the files `cec collect demos` writes) loaded into
// memory as Trajectories, with the rewards and dones the offline-RL methods need.
#pragma once
#include <string>
#include <vector>

#include "cec/baselines/trajectory.h"
#include "cec/data/episode_steps.h"
#include "curricula/curriculum_resolver.h"

namespace cec::baselines {

// Every episode of every level, in curriculum order (level 0 first; Trajectory::level is the
// level's index). Observations as the CEC loader preprocesses them (images uint8 CHW, low-dim
// float32); actions int64 [T] or float32 [T, A]; rewards float32 (episode stores: the recorded raw
// rewards; RoboMimic: `rewards`); dones float32 (RoboMimic: `dones`, which must be 0 or 1; episode
// stores: the recorded dones, 1 at the last step). next_obs: also load RoboMimic's next_obs/<key> (BCQ, CQL); an
// InputError for an episode store, which keeps no per-step next observation. Errors name the file,
// the episode and the key.
std::vector<Trajectory> load_trajectories(const curricula::ResolvedCurriculum& curriculum,
                                          const data::ObsPreprocessing& prep, bool next_obs);

// "N trajectories, S steps, levels [n0, n1, ...], return mean M (min, max)", for the log.
std::string describe(const std::vector<Trajectory>& data);

}  // namespace cec::baselines
