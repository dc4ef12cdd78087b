// The baselines' training loop.
#include "cec/baselines/baseline_trainer.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/zip_check.h"
#include "cec/core/progress.h"
#include "cec/train/checkpoint.h"
#include "cec/train/metrics_log.h"

namespace cec::baselines {

namespace {
constexpr const char* kFormat = "cec-baseline-checkpoint-1";
}

void validate(const BaselineTrainOptions& o, const std::string& where) {
  if (o.steps <= 0) fail_input(where, "train.steps", "a positive number of updates", std::to_string(o.steps));
  if (o.log_every <= 0) fail_input(where, "train.log_every", "a positive count", std::to_string(o.log_every));
  if (o.checkpoint_every <= 0)
    fail_input(where, "train.checkpoint_every", "a positive count", std::to_string(o.checkpoint_every));
  train::check_keep_checkpoints(o.keep_checkpoints, where);
}

void save_baseline_checkpoint(const std::string& path, const Algorithm& algorithm, const BaselineCheckpoint& meta) {
  torch::serialize::OutputArchive ar;
  ar.write("format", c10::IValue(std::string(kFormat)));
  ar.write("method", c10::IValue(algorithm.method()));
  ar.write("step", c10::IValue(meta.step));
  ar.write("elapsed_s", c10::IValue(meta.elapsed_s));
  torch::serialize::OutputArchive sub;
  algorithm.save(sub);
  ar.write("algorithm", sub);
  core::atomic_write_archive(path, ar);
}

BaselineCheckpoint load_baseline_checkpoint(const std::string& path, Algorithm& algorithm) {
  if (!core::file_exists(path)) fail_input(path, "", "a baseline checkpoint file", "no such file");
  torch::serialize::InputArchive ar = core::load_verified_archive(path, "a checkpoint written by `cec train`");
  c10::IValue v;
  if (!ar.try_read("format", v) || !v.isString() || v.toStringRef() != kFormat)
    fail_input(path, "format", kFormat,
               v.isString() ? v.toStringRef() : std::string("no format tag (a CEC policy checkpoint?)"));
  BaselineCheckpoint meta;
  if (!ar.try_read("method", v) || !v.isString()) fail_input(path, "method", "the method's name", "none");
  meta.method = v.toStringRef();
  if (meta.method != algorithm.method())
    fail_input(path, "method", "a checkpoint of " + algorithm.method(), "one of " + meta.method);
  try {
    ar.read("step", v);
    meta.step = v.toInt();
    ar.read("elapsed_s", v);
    meta.elapsed_s = v.toDouble();
    torch::serialize::InputArchive sub;
    ar.read("algorithm", sub);
    algorithm.load(sub);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    fail_input(path, "algorithm", "the networks of the configured " + meta.method, std::string(e.what()));
  }
  return meta;
}

BaselineTrainer::BaselineTrainer(Algorithm& algorithm, BaselineTrainOptions options, std::string run_dir)
    : algorithm_(algorithm), options_(options), run_dir_(std::move(run_dir)), start_(std::chrono::steady_clock::now()) {
  validate(options_, "baseline trainer options");
}

std::string BaselineTrainer::checkpoint_dir() const { return (std::filesystem::path(run_dir_) / "checkpoints").string(); }
std::string BaselineTrainer::metrics_path() const { return (std::filesystem::path(run_dir_) / "metrics.csv").string(); }

core::Rng BaselineTrainer::step_rng(int64_t seed, int64_t step) {
  return core::Rng(core::mix_seed(core::mix_seed(static_cast<uint64_t>(seed), 0xba5e), static_cast<uint64_t>(step)));
}

double BaselineTrainer::elapsed_s() const {
  return elapsed_before_s_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool BaselineTrainer::resume() {
  const auto latest = train::latest_checkpoint(checkpoint_dir());
  if (!latest) return false;
  const BaselineCheckpoint meta = load_baseline_checkpoint(*latest, algorithm_);
  step_ = meta.step;
  elapsed_before_s_ = meta.elapsed_s;
  start_ = std::chrono::steady_clock::now();
  resumed_ = true;
  return true;
}

void BaselineTrainer::save(const std::string& method) {
  core::ensure_dir(checkpoint_dir());
  BaselineCheckpoint meta{step_, elapsed_s(), method};
  save_baseline_checkpoint(train::checkpoint_path(checkpoint_dir(), step_), algorithm_, meta);
  train::prune_checkpoints(checkpoint_dir(), options_.keep_checkpoints);
}

void BaselineTrainer::run(const std::vector<Trajectory>& data,
                          const std::function<void(int64_t, const std::map<std::string, double>&)>& after_step) {
  core::ensure_dir(run_dir_);
  const int64_t per_update = algorithm_.samples_per_update(data);
  std::unique_ptr<train::MetricsLog> metrics;  // opened at the first row: its columns are the method's
  std::vector<std::string> columns;
  core::Progress progress("train " + algorithm_.method(), options_.steps, "steps");
  double window_start = elapsed_s();
  int64_t window_steps = 0;
  while (step_ < options_.steps) {
    core::Rng rng = step_rng(options_.seed, step_);
    const std::map<std::string, double> stats = algorithm_.update(data, rng);
    step_ += 1;
    window_steps += 1;
    const bool final_step = step_ == options_.steps;
    if (step_ % options_.log_every == 0 || final_step) {
      if (!metrics) {
        std::string header = "step";
        for (const auto& [k, v] : stats) {
          (void)v;
          columns.push_back(k);
          header += "," + k;
        }
        header += ",samples_per_s,elapsed_s";
        metrics = std::make_unique<train::MetricsLog>(metrics_path(), resumed_ ? step_ - window_steps : -1, header);
        if (options_.tensorboard) metrics->add_tensorboard(run_dir_);
      }
      const double now = elapsed_s();
      std::vector<double> values;
      for (const auto& k : columns) {
        const auto it = stats.find(k);
        values.push_back(it == stats.end() ? std::nan("") : it->second);
      }
      values.push_back(static_cast<double>(window_steps * per_update) / std::max(now - window_start, 1e-9));
      values.push_back(now);
      metrics->append_values(step_, values);
      window_start = now;
      window_steps = 0;
    }
    if (step_ % options_.checkpoint_every == 0 || final_step) save(algorithm_.method());
    char extra[64];
    const auto loss = stats.find("loss");
    std::snprintf(extra, sizeof extra, "loss %.4f", loss == stats.end() ? std::nan("") : loss->second);
    progress.update(step_, extra);
    if (after_step) after_step(step_, stats);
  }
  progress.finish();
}

}  // namespace cec::baselines
