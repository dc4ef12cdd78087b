// One training run in its run folder.
#include "cec/train/train_run.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/dist/group.h"
#include "cec/train/checkpoint.h"
#include "cec/train/trainer.h"
#include "models/seeded_init.h"

namespace cec::train {

RunResult run_training(const TrainConfig& config_in, bool resume, const std::string& resolved_yaml,
                       const std::string& where) {
  validate(config_in, where);
  TrainConfig config = config_in;
  RunResult result;
  result.run_dir = config.run_dir();
  const std::string ckpt_dir = (std::filesystem::path(result.run_dir) / "checkpoints").string();

  // A data-parallel job (WORLD_SIZE > 1): each rank takes its block of every batch's sequences.
  const std::shared_ptr<dist::Group> group = dist::world();
  const bool lead = !group || group->is_lead();
  if (group) {
    const bool synthetic = config.source == DataSource::kSynthetic;
    const int64_t B = synthetic ? config.synthetic.batch_size : config.data.loader.batch_size;
    if (B % group->world_size() != 0)
      fail_input(where, synthetic ? "synthetic.batch_size" : "data.loader.batch_size",
                 "a multiple of WORLD_SIZE = " + std::to_string(group->world_size()) +
                     " (the batch is the job's; each rank trains on batch_size / WORLD_SIZE sequences of it)",
                 std::to_string(B));
    const auto [begin, end] = dist::shard_range(B, group->rank(), group->world_size());
    auto& rows = synthetic ? config.synthetic.row_begin : config.data.loader.row_begin;
    auto& rows_end = synthetic ? config.synthetic.row_end : config.data.loader.row_end;
    rows = begin;
    rows_end = end;
  }

  // Rank 0 checks and prepares the run folder; the others stop with its error if it fails.
  std::string problem;
  if (lead) {
    try {
      require_new_run(result.run_dir, config.name, resume, where);
      core::ensure_dir(result.run_dir);
      core::atomic_write_text((std::filesystem::path(result.run_dir) / "config.yaml").string(), resolved_yaml);
    } catch (const std::exception& e) {
      if (group) group->broadcast_bytes(e.what(), 0, "starting the run");
      throw;
    }
  }
  if (group) {
    problem = group->broadcast_bytes(problem, 0, "starting the run");
    if (!problem.empty()) throw Error(group->name() + ": rank 0 could not start the run: " + problem);
  }

  std::unique_ptr<data::BatchSource> source;
  std::unique_ptr<data::SequenceLoader> validation;
  if (config.source == DataSource::kSynthetic) {
    source = std::make_unique<SyntheticSource>(config.synthetic);
  } else {
    auto loaders = data::make_loaders(config.data, where);
    source = std::move(loaders.train);
    if (lead) validation = std::move(loaders.validation);
  }

  // Parameter initialisation draws from LibTorch's global generator: seeded for a reproducible run,
  // and guarded so that runs started on several threads at once get the same weights.
  models::CecPolicy policy =
      models::seeded_init(static_cast<uint64_t>(config.train.seed), [&] { return models::CecPolicy(config.policy); });
  Trainer trainer(policy, config.train, result.run_dir);
  trainer.set_tensorboard(config.tensorboard);
  if (group) {
    trainer.set_group(group);
    if (lead) spdlog::info("data-parallel training: {} ranks, {} sequences per rank and step", group->world_size(),
                           config.source == DataSource::kSynthetic ? config.synthetic.row_end - config.synthetic.row_begin
                                                        : config.data.loader.row_end - config.data.loader.row_begin);
  }
  if (validation) trainer.set_validation([&validation](int64_t i) { return validation->make_batch(i); });
  if (resume) {
    const bool resumed = trainer.resume(*source);
    if (lead) {
      if (resumed) spdlog::info("resuming {} from step {}", result.run_dir, trainer.steps_done());
      else spdlog::info("no checkpoint in {}: starting from step 0", ckpt_dir);
    }
  }
  result.start_step = trainer.steps_done();
  trainer.run(*source);
  result.steps_done = trainer.steps_done();
  return result;
}

}  // namespace cec::train
