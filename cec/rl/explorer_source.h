// The exploring demonstrator as a recorded source (the positive control of cross-episodic memory,
// docs/science.md): `worlds` worlds of the maze task, each played for `episodes_per_world`
// consecutive episodes on one maze, goal and spawn pose by envs::maze::Explorer, which remembers
// across a world's episodes where the goal is once it has seen it. Recorded like a PPO source (an
// episode store, learning order = recording order), so the curricula and the loader read it as
// they read PPO's learning; each episode's extra attributes say its world and its episode in it.
#pragma once
#include <cstdint>
#include <string>

#include "envs/maze/maze_env.h"

namespace cec::rl {

// What the recording holds: how many worlds and episodes, and the noise (the knobs an experiment
// config sets; maze_experiment's `explorer:` section is this struct).
struct ExplorerData {
  int64_t worlds = 60;              // blocks of episodes_per_world episodes
  int64_t episodes_per_world = 9;
  // true: a block's episodes share one world (drawn from the block's seed); false: every episode
  // draws its own world (from its own seed), so the demonstrator explores every episode: the
  // factor study's control where memory across episodes cannot pay.
  bool keep_world = true;
  // The probability of a uniformly random action instead of the demonstrator's, linear from
  // noise_start at a world's first episode to noise_end at its last (in-context RL's noise
  // distillation: a run of episodes that improves). 0, 0: the demonstrator as it is.
  double noise_start = 0.0;
  double noise_end = 0.0;
  // Which action a noisy step records: false (executed) the random action taken, as in-context
  // RL's noise distillation records it; true (demonstrator) the action the demonstrator chose at
  // that state while the random one is executed (DART's noise injection, Laskey et al. 2017):
  // states off the demonstrator's path labelled with the action that recovers from them.
  bool demonstrator_labels = false;

  template <class V>
  void fields(V& v) {
    v("worlds", worlds);
    v("episodes_per_world", episodes_per_world);
    v("keep_world", keep_world);
    v("noise_start", noise_start);
    v("noise_end", noise_end);
    v("demonstrator_labels", demonstrator_labels);
  }
};

// A recording: the data knobs, the env it is played in and its seed.
struct ExplorerSourceOptions : ExplorerData {
  envs::maze::MazeEnvOptions env;   // world_episodes is set by keep_world
  uint64_t seed = 0;

  template <class V>
  void fields(V& v) {
    v("env", env);
    ExplorerData::fields(v);
    v("seed", seed);
  }
};

// Checks the options (InputError naming `where` and the key): counts >= 1, noise in [0, 1], a grid
// task (the watermaze has no cells to explore), a symbolic observation.
void validate(const ExplorerSourceOptions& options, const std::string& where);

// What a recording holds: success rate of the episodes at each index within a world.
struct ExplorerSourceSummary {
  std::vector<double> success_by_world_episode;  // [episodes_per_world]
  int64_t episodes = 0;
};

// The summary of the store `record_explorer` wrote, from its metadata alone (each episode's
// "world_episode" attribute and success; episodes without it are not counted).
ExplorerSourceSummary summarise_explorer_store(const std::string& store, int64_t episodes_per_world);

// Records into `store` (an episode store folder; "symbolic" observations as the policy reads
// them). Episode i = block i / K, its episode i % K; block w's world drawn from mix_seed(seed, w)
// (keep_world; else episode i's from mix_seed(seed + 2, i)), the noise of episode i from
// mix_seed(seed + 1, i), so the recording depends on the options only.
// Resumes: the world of the first missing episode is played again from its first episode (the
// demonstrator's memory needs the world's earlier episodes; other worlds do not matter to it),
// and only the missing episodes are written; a complete store is only summarised.
ExplorerSourceSummary record_explorer(const ExplorerSourceOptions& options, const std::string& store,
                                      const std::string& where);

}  // namespace cec::rl
