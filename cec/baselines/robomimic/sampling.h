// Training samples of the RoboMimic baselines drawn from whole demonstrations: fixed-length windows
// of consecutive steps (BC-RNN, robomimic's SequenceDataset with pad_seq_length) and single
// transitions with next_obs, reward and done (BCQ and CQL, seq_length = n_step = 1).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "cec/baselines/trajectory.h"
#include "cec/core/rng.h"
#include "models/obs_spec.h"

namespace cec::baselines::robomimic {

// `batch` windows of seq_len steps. Each starts at a (demo, step) pair drawn uniformly over all
// pairs of all demos (so demos are weighted by their length); steps past a demo's end repeat its
// last step (observation and action). Observation keys are those of the first trajectory.
// cec::InputError for empty data, batch or seq_len < 1, or trajectories without actions.
WindowBatch sample_windows(const std::vector<Trajectory>& data, int64_t batch, int64_t seq_len, core::Rng& rng);

// `batch` transitions, each a step drawn uniformly over all steps of all demos, with that step's
// next_obs, reward and done. cec::InputError for empty data or a trajectory lacking next_obs (or a
// key of it), rewards or dones.
TransitionBatch sample_transitions(const std::vector<Trajectory>& data, int64_t batch, core::Rng& rng);

// Checks the training set against a method's configuration before the first update: every
// observation key with its per-step shape [T, shape...], actions [T, action_dim] float, and, when
// `transitions`, next_obs with the same keys and shapes, rewards [T] and dones [T].
// cec::InputError naming `where`, the trajectory's source and the key.
void check_data(const std::vector<Trajectory>& data, const std::vector<core::ObsSpec>& observations,
                int64_t action_dim, bool transitions, const std::string& where);

}  // namespace cec::baselines::robomimic
