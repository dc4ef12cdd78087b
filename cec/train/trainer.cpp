// The imitation trainer.
#include "cec/train/trainer.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <unistd.h>

#include "cec/core/csv.h"
#include "cec/core/error.h"
#include "cec/core/grad_norm.h"
#include "cec/core/fs.h"
#include "cec/train/batch_loss.h"
#include "cec/train/checkpoint.h"
#include "cec/train/schedule.h"
#include "cec/train/torch_rng.h"

namespace cec::train {

namespace {
void set_lr(torch::optim::Optimizer& opt, double lr) {
  for (auto& group : opt.param_groups()) group.options().set_lr(lr);
}

// Validates before the device string is parsed, so that a bad option is an InputError.
torch::Device checked_device(const TrainerOptions& o) {
  validate(o, "trainer options");
  return torch::Device(o.device);
}
}  // namespace

Trainer::Trainer(models::CecPolicy policy, TrainerOptions options, std::string run_dir)
    : TrainingLoop(std::move(run_dir)),
      policy_(std::move(policy)),
      options_(std::move(options)),
      device_(checked_device(options_)),
      rng_(core::mix_seed(static_cast<uint64_t>(options_.seed), 0x77a1)) {
  policy_->to(device_);
  optimizer_ = std::make_unique<torch::optim::AdamW>(
      policy_->parameters(),
      torch::optim::AdamWOptions(learning_rate(options_, 0)).weight_decay(options_.weight_decay));
}

void Trainer::set_group(std::shared_ptr<dist::Group> group) {
  group_ = std::move(group);
  sync_.reset();
  if (!group_) return;
  {
    torch::NoGradGuard no_grad;
    for (auto& p : policy_->parameters()) group_->broadcast(p, 0, "broadcasting the initial parameters");
    for (auto& b : policy_->buffers()) group_->broadcast(b, 0, "broadcasting the initial buffers");
  }
  sync_ = std::make_unique<dist::GradientSync>(group_, policy_->parameters(),
                                               static_cast<int64_t>(options_.dist.bucket_mb * 1024 * 1024));
  check_in_sync("at the start");
}

void Trainer::check_in_sync(const std::string& when) {
  if (!group_) return;
  dist::check_same_on_all_ranks(*group_, dist::checksum(policy_->parameters()), "parameters", when);
}

bool Trainer::resume(data::BatchSource& source) {
  if (!group_) {
    const auto latest = newest_checkpoint();
    if (!latest) return false;
    restore(*latest, source);
    return true;
  }
  // Rank 0's newest checkpoint, as bytes, to every rank.
  std::string bytes, name;
  if (group_->is_lead()) {
    if (const auto latest = newest_checkpoint()) {
      name = *latest;
      bytes = core::read_text(*latest);
    }
  }
  name = group_->broadcast_bytes(name, 0, "sharing the checkpoint's name");
  bytes = group_->broadcast_bytes(bytes, 0, "sharing the checkpoint " + name);
  if (name.empty()) return false;
  if (group_->is_lead()) {
    restore(name, source);
  } else {
    const std::string tmp = (std::filesystem::temp_directory_path() /
                             ("cec-resume-rank" + std::to_string(group_->rank()) + "-" + std::to_string(::getpid()) + ".pt"))
                                .string();
    core::atomic_write_text(tmp, bytes);
    try {
      restore(tmp, source);
    } catch (...) {
      std::filesystem::remove(tmp);
      throw;
    }
    std::filesystem::remove(tmp);
  }
  check_in_sync("after resuming from " + name);
  return true;
}

void Trainer::restore(const std::string& path, data::BatchSource& source) {
  const CheckpointMeta meta = load_checkpoint(path, *policy_, optimizer_.get());
  if (meta.schedule_step != meta.step)
    fail_input(path, "schedule_step", "the checkpoint's step " + std::to_string(meta.step),
               std::to_string(meta.schedule_step));
  source.set_state(meta.source_state);
  rng_.set_state(meta.rng_state);
  if (meta.torch_rng_state.defined() && meta.torch_rng_state.numel() > 0) set_torch_rng_state(meta.torch_rng_state);
  resumed_at(meta.step, meta.elapsed_s);
}

StepStats Trainer::step(const data::Batch& batch) {
  policy_->train();
  optimizer_->zero_grad();
  if (group_) {
    // This step's random draws (the trainer's Rng: camera crops) from (seed, step, rank): the
    // same on resume, different per rank. LibTorch's global generator is not used after init.
    rng_ = core::Rng(core::mix_seed(core::mix_seed(static_cast<uint64_t>(options_.seed), 0x5eed0000ull + step_),
                                    static_cast<uint64_t>(group_->rank())));
  }
  const BatchLoss bl = batch_loss(*policy_, batch, options_.cross_episodic, device_, &rng_);
  StepStats st;
  st.step = step_ + 1;
  st.tokens = bl.valid_steps;
  const double local_loss = bl.loss.item<double>();
  st.loss = local_loss;
  torch::Tensor loss = bl.loss;
  if (group_) {
    // The job's loss: NLL summed over every rank's valid steps, divided by their total count.
    torch::Tensor sums = torch::tensor({local_loss * static_cast<double>(bl.valid_steps),
                                        static_cast<double>(bl.valid_steps)}, torch::kFloat64);
    group_->all_reduce_sum(sums, "the loss of step " + std::to_string(step_ + 1));
    const double total_valid = sums[1].item<double>();
    st.loss = sums[0].item<double>() / total_valid;
    st.tokens = static_cast<int64_t>(total_valid);
    loss = bl.loss * (static_cast<double>(bl.valid_steps) / total_valid);
  }
  if (!std::isfinite(st.loss)) {
    throw Error("training stopped at step " + std::to_string(step_ + 1) + ": non-finite loss (" +
                std::to_string(st.loss) + ")" +
                (std::isfinite(local_loss) ? " from another rank's batch (see its log)" : "") +
                " on the batch of sequences " + sources_text(batch));
  }
  if (sync_) sync_->prepare();
  loss.backward();
  if (sync_) {
    sync_->finish();
    st.comm_wait_s = sync_->last_wait_s();
  }
  const auto params = policy_->parameters();
  st.grad_norm =
      core::clip_grad_norm(params, options_.grad_clip > 0 ? options_.grad_clip : std::numeric_limits<double>::infinity());
  if (!std::isfinite(st.grad_norm)) {
    optimizer_->zero_grad();
    throw Error("training stopped at step " + std::to_string(step_ + 1) + ": non-finite gradient norm (loss " +
                std::to_string(st.loss) + ") on the batch of sequences " + sources_text(batch));
  }
  st.lr = learning_rate(options_, step_);
  set_lr(*optimizer_, st.lr);
  optimizer_->step();
  step_ += 1;
  if (group_ && options_.dist.check_every > 0 && step_ % options_.dist.check_every == 0)
    check_in_sync("after step " + std::to_string(step_));
  return st;
}

void Trainer::save_checkpoint(const data::BatchSource& source) {
  save_source_ = &source;
  save_step_checkpoint(options_.keep_checkpoints);
}

void Trainer::loop_save(const std::string& path) {
  CheckpointMeta meta;
  meta.step = step_;
  meta.schedule_step = step_;
  meta.source_state = save_source_->state();
  meta.rng_state = rng_.state();
  meta.torch_rng_state = torch_rng_state();
  meta.elapsed_s = elapsed_s();
  train::save_checkpoint(path, *policy_, *optimizer_, meta);
}

void Trainer::set_validation(std::function<data::Batch(int64_t)> batch) { validation_ = std::move(batch); }

double Trainer::validation_loss() {
  if (!validation_) return std::numeric_limits<double>::quiet_NaN();
  const HeldOutLoss v = held_out_loss(*policy_, options_.validate_batches, validation_, options_.cross_episodic, device_);
  if (is_lead()) {
    // The latest validation's NLL per episode of a sequence: does the model read earlier episodes?
    std::string csv = "episode,steps,val_loss,step\n";
    for (size_t e = 0; e < v.by_episode.nll.size(); ++e) {
      if (v.by_episode.steps[e] <= 0) continue;
      csv += std::to_string(e) + "," + std::to_string(static_cast<int64_t>(v.by_episode.steps[e])) + "," +
             core::csv_number(v.by_episode.mean(e)) + "," + std::to_string(step_) + "\n";
    }
    core::ensure_dir(run_dir());
    core::atomic_write_text(run_dir() + "/val_loss_by_episode.csv", csv);
  }
  return v.nll;
}

void Trainer::run(data::BatchSource& source, const std::function<void(const StepStats&)>& after_step) {
  run_source_ = &source;
  save_source_ = &source;
  after_step_ = after_step;
  val_loss_ = std::numeric_limits<double>::quiet_NaN();
  // Distributed: rank 0 alone writes metrics and checkpoints, validates and shows progress.
  run_loop(LoopCadence{options_.steps_to_train(), options_.log_every, options_.checkpoint_every,
                       options_.keep_checkpoints, tensorboard_},
           is_lead(), "train");
  run_source_ = nullptr;
  after_step_ = {};
}

double Trainer::loop_step() {
  last_ = step(run_source_->next());
  return static_cast<double>(last_.tokens);
}

bool Trainer::loop_forces_row(bool final_step) {
  validated_ = validation_ && options_.validate_every > 0 && (step_ % options_.validate_every == 0 || final_step);
  if (validated_) val_loss_ = validation_loss();
  return validated_;
}

void Trainer::loop_row(MetricsLog& log, double per_s, double elapsed_s) {
  log.append(MetricsRow{step_, last_.loss, last_.lr, last_.grad_norm, per_s, elapsed_s,
                        validated_ ? val_loss_ : std::numeric_limits<double>::quiet_NaN()});
}

std::string Trainer::loop_progress() const {
  char extra[96];
  if (std::isnan(val_loss_)) std::snprintf(extra, sizeof extra, "loss %.4f, lr %.2e", last_.loss, last_.lr);
  else std::snprintf(extra, sizeof extra, "loss %.4f, val %.4f, lr %.2e", last_.loss, val_loss_, last_.lr);
  return extra;
}

void Trainer::loop_after_step() {
  if (after_step_) after_step_(last_);
}

}  // namespace cec::train
