// One training run in its run folder.
#include "cec/train/train_run.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/train/checkpoint.h"
#include "cec/train/trainer.h"
#include "models/seeded_init.h"

namespace cec::train {

RunResult run_training(const TrainConfig& config, bool resume, const std::string& resolved_yaml,
                       const std::string& where) {
  validate(config, where);
  RunResult result;
  result.run_dir = config.run_dir();
  const std::string ckpt_dir = (std::filesystem::path(result.run_dir) / "checkpoints").string();
  if (!resume && !list_checkpoints(ckpt_dir).empty())
    fail_input(where, "name", "a new run name, or --resume to continue the run",
               "'" + config.name + "' whose folder " + result.run_dir + " already holds checkpoints");
  core::ensure_dir(result.run_dir);
  core::atomic_write_text((std::filesystem::path(result.run_dir) / "config.yaml").string(), resolved_yaml);

  std::unique_ptr<data::BatchSource> source;
  std::unique_ptr<data::SequenceLoader> validation;
  if (config.source == "synthetic") {
    source = std::make_unique<SyntheticSource>(config.synthetic);
  } else {
    auto loaders = data::make_loaders(config.data, where);
    source = std::move(loaders.train);
    validation = std::move(loaders.validation);
  }

  // Parameter initialisation draws from LibTorch's global generator: seeded for a reproducible run,
  // and guarded so that runs started on several threads at once get the same weights.
  models::CecPolicy policy =
      models::seeded_init(static_cast<uint64_t>(config.train.seed), [&] { return models::CecPolicy(config.policy); });
  Trainer trainer(policy, config.train, result.run_dir);
  if (validation) trainer.set_validation([&validation](int64_t i) { return validation->make_batch(i); });
  if (resume) {
    if (trainer.resume(*source))
      spdlog::info("resuming {} from step {}", result.run_dir, trainer.steps_done());
    else
      spdlog::info("no checkpoint in {}: starting from step 0", ckpt_dir);
  }
  result.start_step = trainer.steps_done();
  trainer.run(*source);
  result.steps_done = trainer.steps_done();
  return result;
}

}  // namespace cec::train
