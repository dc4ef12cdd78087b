// Recording the exploring demonstrator.
#include "cec/rl/explorer_source.h"

#include <algorithm>

#include "cec/core/error.h"
#include "cec/core/rng.h"
#include "cec/io/episode_reader.h"
#include "cec/io/episode_writer.h"
#include "envs/maze/explorer.h"

namespace cec::rl {

void validate(const ExplorerSourceOptions& o, const std::string& where) {
  if (o.worlds < 1) fail_input(where, "worlds", "an integer >= 1", std::to_string(o.worlds));
  if (o.episodes_per_world < 1)
    fail_input(where, "episodes_per_world", "an integer >= 1", std::to_string(o.episodes_per_world));
  for (auto [key, v] : {std::pair<const char*, double>{"noise_start", o.noise_start}, {"noise_end", o.noise_end}})
    if (!(v >= 0.0 && v <= 1.0)) fail_input(where, key, "a probability in [0, 1]", std::to_string(v));
  if (o.env.task == "watermaze")
    fail_input(where, "env.task", "a grid task (goal_maze, obstructed_goal_maze, irreversible_path)", "watermaze");
  if (o.env.observation != envs::maze::ObservationMode::kSymbolic)
    fail_input(where, "env.observation", "symbolic (the recorded field)", std::string("'") + core::enum_name(o.env.observation) + "'");
}

ExplorerSourceSummary summarise_explorer_store(const std::string& store, int64_t episodes_per_world) {
  io::EpisodeReader reader(store);
  ExplorerSourceSummary summary;
  std::vector<double> hits(static_cast<size_t>(episodes_per_world), 0.0), n(hits.size(), 0.0);
  for (const auto& info : reader.episodes()) {
    const auto it = info.extra.find("world_episode");
    if (it == info.extra.end()) continue;
    const int64_t k = std::get<int64_t>(it->second);
    if (k < 0 || k >= episodes_per_world) continue;
    hits[static_cast<size_t>(k)] += info.success ? 1.0 : 0.0;
    n[static_cast<size_t>(k)] += 1.0;
    ++summary.episodes;
  }
  for (size_t k = 0; k < hits.size(); ++k) hits[k] = n[k] > 0 ? hits[k] / n[k] : 0.0;
  summary.success_by_world_episode = std::move(hits);
  return summary;
}

ExplorerSourceSummary record_explorer(const ExplorerSourceOptions& o, const std::string& store,
                                      const std::string& where) {
  validate(o, where);
  const int64_t K = o.episodes_per_world, total = o.worlds * K;
  int64_t first = 0, frames = 0;  // the first episode to play, and the frames before it
  {
    io::EpisodeWriter writer(store);
    const int64_t already = writer.size();
    if (already > total)
      fail_input(store, "episodes", "at most " + std::to_string(total) + " (worlds x episodes_per_world)",
                 std::to_string(already) + " episodes: a store of other options");
    // A kept world's demonstrator needs that world's earlier episodes: start at the world's first.
    first = o.keep_world ? already / K * K : already;
    if (first > 0) frames = io::EpisodeReader(store).info(first - 1).stage_frames;
    if (already < total) {
      envs::maze::MazeEnvOptions env_options = o.env;
      env_options.world_episodes = o.keep_world ? static_cast<int>(K) : 1;
      const auto env = envs::maze::make_env(env_options, where);
      const envs::maze::MazeEnv* maze = envs::maze::find_maze_env(*env);
      check(maze != nullptr, "record_explorer: not a maze env");
      const auto& field = env->spec().observations.at(0);
      const int64_t n_actions = env->spec().action.num_actions;
      envs::maze::Explorer explorer;
      for (int64_t i = first; i < total; ++i) {
        const int64_t w = i / K, k = i % K;
        const double noise =
            K == 1 ? o.noise_start : o.noise_start + (o.noise_end - o.noise_start) * double(k) / double(K - 1);
        core::Rng rng(core::mix_seed(o.seed + 1, static_cast<uint64_t>(i)));
        envs::EpisodeConfig config;
        config.seed = o.keep_world ? core::mix_seed(o.seed, static_cast<uint64_t>(w))
                                   : core::mix_seed(o.seed + 2, static_cast<uint64_t>(i));
        const envs::Observation* obs = &env->reset(config);
        check(maze->world_episode() == (o.keep_world ? k : 0),
              "record_explorer: the env's world episode count disagrees with the recording's");
        std::vector<torch::Tensor> frames_t;
        std::vector<int64_t> actions;
        std::vector<float> rewards;
        bool success = false;
        double ret = 0;
        for (;;) {
          frames_t.push_back(torch::from_blob(const_cast<uint8_t*>(obs->data(0)), field.shape, torch::kUInt8).clone());
          const int64_t chosen = explorer.act(*maze);
          int64_t a = chosen;
          if (noise > 0 && rng.uniform() < noise) a = rng.uniform_int(0, n_actions - 1);
          const envs::StepResult r = env->step(a);
          actions.push_back(o.demonstrator_labels ? chosen : a);
          rewards.push_back(static_cast<float>(r.info.raw_reward));
          ret += r.info.raw_reward;
          obs = r.obs;
          if (r.done) {
            success = r.success;
            break;
          }
        }
        frames += static_cast<int64_t>(actions.size());
        if (i < already) continue;  // replayed for the demonstrator's memory, already stored
        io::Episode ep;
        ep.info.task = o.env.task;
        ep.info.difficulty = maze->difficulty();
        ep.info.stage_update = i;  // learning order: the recording's order
        ep.info.stage_frames = frames;
        ep.info.episode_return = ret;
        ep.info.success = success;
        ep.info.seed = static_cast<int64_t>(config.seed);
        ep.info.extra["world"] = w;
        ep.info.extra["world_episode"] = k;
        ep.info.extra["noise"] = noise;
        const int64_t T = static_cast<int64_t>(actions.size());
        ep.obs[field.key] = torch::stack(frames_t);
        ep.actions = torch::tensor(actions, torch::kInt64);
        ep.rewards = torch::from_blob(rewards.data(), {T}, torch::kFloat32).clone();
        ep.dones = torch::zeros({T}, torch::kBool);
        ep.dones[T - 1] = true;
        writer.append(ep);
      }
    }
    writer.close();
  }
  return summarise_explorer_store(store, K);
}

}  // namespace cec::rl
