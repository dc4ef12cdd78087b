// Training checkpoints: one file per saved step holding the model's parameters and buffers, the
// AdamW state, the schedule step, RNG states and the batch source's position. Written atomically.
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cec::train {

// Everything in a checkpoint besides the model and the optimiser.
struct CheckpointMeta {
  int64_t step = 0;           // optimiser steps done
  int64_t schedule_step = 0;  // step the schedule resumes at (equals `step`: the schedule is a
                              // pure function of it, stored so that a reader need not know that)
  std::string source_state;   // BatchSource::state()
  std::string rng_state;      // the trainer's core::Rng
  torch::Tensor torch_rng_state;  // LibTorch's default CPU generator (augmentations, init)
  double elapsed_s = 0.0;         // wall time of all runs up to `step`
};

// runs/<name>/checkpoints/step_00001000.pt
std::string checkpoint_path(const std::string& dir, int64_t step);
// (step, path) of every checkpoint file in `dir`, ascending by step; temporaries are ignored.
std::vector<std::pair<int64_t, std::string>> list_checkpoints(const std::string& dir);
std::optional<std::string> latest_checkpoint(const std::string& dir);

// The run-folder rules every trainer (CEC and the baselines) follows, in one place:
// `train.keep_checkpoints` is 0 (keep all) or a positive count (errors name `where` and the key);
void check_keep_checkpoints(int64_t keep, const std::string& where);
// after a checkpoint is written, all but the newest `keep` of `dir` are removed (0 keeps all);
void prune_checkpoints(const std::string& dir, int64_t keep);
// a run starts in a folder without checkpoints unless it resumes (errors name the run `name`,
// its folder and --resume).
void require_new_run(const std::string& run_dir, const std::string& name, bool resume, const std::string& where);

// Atomic: a kill at any moment leaves either no file or the complete one.
void save_checkpoint(const std::string& path, const torch::nn::Module& model, const torch::optim::Optimizer& optimizer,
                     const CheckpointMeta& meta);
// Restores model (and optimiser when given) in place; fails naming the file when the file is not a
// checkpoint or its parameters do not match the model (names, shapes, dtypes).
CheckpointMeta load_checkpoint(const std::string& path, torch::nn::Module& model, torch::optim::Optimizer* optimizer);
// What identifies a checkpoint's weights without the policy config: its step, its parameter
// tensors and an FNV-1a 64 checksum of their bytes (dist::checksum), equal for bitwise-equal
// parameters. `cec checkpoint info` prints it (kill-and-resume checks, replicas, machines).
struct CheckpointDigest {
  int64_t step = 0;
  int64_t tensors = 0;
  int64_t values = 0;
  uint64_t checksum = 0;
};
CheckpointDigest digest_checkpoint(const std::string& path);
// A checkpoint file's bytes, verified (a missing or damaged file is an InputError naming it), and
// the digest of such bytes: for a reader that reads a file once and must first learn which kind
// of checkpoint it holds (`cec checkpoint info`: CEC's or a baseline's).
std::string read_checkpoint_bytes(const std::string& path);
CheckpointDigest digest_checkpoint_bytes(const std::string& bytes, const std::string& path);

// Only the model weights (evaluation, export).
void load_model_weights(const std::string& path, torch::nn::Module& model);

}  // namespace cec::train
