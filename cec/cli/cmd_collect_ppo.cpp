// `cec collect ppo CONFIG`: train a PPO source agent on a maze task (optionally level by level)
// and record every episode it plays into <run>/episodes; resumable after a kill.
#include <torch/torch.h>

#include <cstdio>
#include <filesystem>

#include "cec/cli/command.h"
#include "cec/core/yaml_bind.h"
#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/progress.h"
#include "cec/dist/dist_env.h"
#include "cec/rl/ppo_learner.h"

namespace {

const char* kCollectPpoHelp = R"(cec collect ppo CONFIG [key=value ...] [--out DIR] [--resume]

Trains a PPO agent (encoder -> GRU -> actor/critic) on the maze task of CONFIG and records every
episode it finishes while learning, with its learning stage (update index, frames), task,
difficulty, return and success, into DIR/episodes (the learning-progress dataset). With `levels`
set it trains level by level, each level starting from the previous level's agent (curriculum RL;
the task-difficulty dataset).

  CONFIG          a YAML file of PpoOptions (scripts/configs/ppo_*.yaml); keys in docs/ppo.md
  key=value       overrides, e.g. total_frames=100000 env.difficulty=5 num_envs=8
  --out DIR       run folder (default runs/<config name>)
  --resume        continue the run in DIR from its checkpoint (same config required)

Under `cec launch --nproc N` each rank r trains its own agent (seed + 1000 r) into DIR/rank_<r>;
a curriculum source naming DIR reads all N shards as one source (docs/distributed.md).

Writes DIR/config.yaml, DIR/episodes/ (episode store), DIR/checkpoint.pt (training state),
DIR/policy_level<i>.pt after each level, DIR/policy_final.pt (the RL oracle, or the curriculum RL
oracle when levels are set), DIR/metrics.csv and DIR/learning_curve.png.)";

int run_collect_ppo(const std::vector<std::string>& argv) {
  cec::core::Args args(argv, {"--resume", "--help"});
  args.allow_only({"--resume", "--out", "--help"});
  const std::string config = args.positional(0, "CONFIG (a scripts/configs/ppo_*.yaml file)");
  auto options = cec::config::load_options<cec::rl::PpoOptions>(config, args.overrides());
  std::string out = args.get("--out", "runs/" + std::filesystem::path(config).stem().string());
  // As rank r of N (`cec launch --nproc N`): an independent agent with seed + 1000 r recording its
  // own shard DIR/rank_<r>; a curriculum naming DIR reads the N shards as one source.
  if (const auto job = cec::dist::env_from_process(); job && job->world_size > 1) {
    out += "/rank_" + std::to_string(job->rank);
    options.seed += 1000 * static_cast<int64_t>(job->rank);
  }
  const bool resume = args.has("--resume");
  cec::core::ensure_dir(out);
  const std::string resolved = cec::config::dump(cec::config::to_yaml(options));
  const std::string config_path = out + "/config.yaml";
  if (resume && cec::core::file_exists(config_path)) {
    // Compared as options, not text: a key the run's file predates reads as its default, and
    // `tensorboard` (what is logged, not what is learned) may differ.
    auto saved = cec::config::load_options<cec::rl::PpoOptions>(config_path, {});
    saved.tensorboard = options.tensorboard;
    if (cec::config::dump(cec::config::to_yaml(saved)) != resolved)
      cec::fail_input(config_path, "config", "the same resolved config as the run being resumed",
                      "a different one (compare with the config and overrides given now)");
  }
  cec::rl::PpoLearner learner(options, out, config);
  cec::rl::LevelPlan plan = cec::rl::plan_levels(options, config);
  int64_t total = 0;
  for (auto f : plan.frames) total += f;
  cec::core::Progress progress("ppo " + options.env.task, total, "frames");
  // The config is written only once the options are known to be valid.
  cec::core::atomic_write_text(config_path, resolved);
  learner.run(resume, [&](const cec::rl::UpdateStats& s) {
    char extra[128];
    std::snprintf(extra, sizeof extra, "level %d (d=%g) success %.2f return %.2f", s.level, s.difficulty,
                  s.success_rate, s.mean_return);
    progress.update(s.frames, extra);
  });
  progress.finish();
  std::printf("run folder: %s (episodes, checkpoint.pt, policy_final.pt, metrics.csv, learning_curve.png)\n",
              out.c_str());
  return 0;
}

}  // namespace

CEC_COMMAND("collect ppo", "train PPO source agents on a maze task and record every episode they play", kCollectPpoHelp,
            run_collect_ppo);
