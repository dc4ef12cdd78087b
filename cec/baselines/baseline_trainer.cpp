// The baselines' training loop.
#include "cec/baselines/baseline_trainer.h"

#include <torch/script.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/zip_check.h"
#include "cec/dist/group.h"
#include "cec/train/checkpoint.h"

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

std::optional<BaselineDigest> digest_baseline_archive(const std::string& archive, const std::string& path) {
  // The archive is a TorchScript module: the values it wrote are its attributes, every tensor the
  // method wrote a parameter or buffer of it or of a submodule (a sub-archive), named by its path.
  std::istringstream bytes(archive);
  torch::jit::Module module;
  try {
    module = torch::jit::load(bytes);
  } catch (const std::exception& e) {
    fail_input(path, "", "a checkpoint written by `cec train`", std::string("an unreadable file (") + e.what() + ")");
  }
  auto text = [&](const char* key) {
    return module.hasattr(key) && module.attr(key).isString() ? module.attr(key).toStringRef() : std::string();
  };
  if (text("format") != kFormat) return std::nullopt;
  BaselineDigest out;
  out.method = text("method");
  if (out.method.empty()) fail_input(path, "method", "the method's name", "none");
  if (!module.hasattr("step") || !module.attr("step").isInt()) fail_input(path, "step", "the checkpoint's step", "none");
  out.digest.step = module.attr("step").toInt();
  std::vector<std::pair<std::string, torch::Tensor>> named;
  for (const auto& p : module.named_parameters(true)) named.emplace_back(p.name, p.value);
  for (const auto& b : module.named_buffers(true)) named.emplace_back(b.name, b.value);
  std::sort(named.begin(), named.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<torch::Tensor> tensors;
  for (const auto& [name, t] : named) {
    tensors.push_back(t);
    out.digest.values += t.numel();
  }
  out.digest.tensors = static_cast<int64_t>(tensors.size());
  out.digest.checksum = dist::checksum(tensors);
  return out;
}

BaselineTrainer::BaselineTrainer(Algorithm& algorithm, BaselineTrainOptions options, std::string run_dir)
    : TrainingLoop(std::move(run_dir)), algorithm_(algorithm), options_(options) {
  validate(options_, "baseline trainer options");
}

core::Rng BaselineTrainer::step_rng(int64_t seed, int64_t step) {
  return core::Rng(core::mix_seed(core::mix_seed(static_cast<uint64_t>(seed), 0xba5e), static_cast<uint64_t>(step)));
}

bool BaselineTrainer::resume() {
  const auto latest = newest_checkpoint();
  if (!latest) return false;
  const BaselineCheckpoint meta = load_baseline_checkpoint(*latest, algorithm_);
  resumed_at(meta.step, meta.elapsed_s);
  return true;
}

void BaselineTrainer::run(const std::vector<Trajectory>& data,
                          const std::function<void(int64_t, const std::map<std::string, double>&)>& after_step) {
  data_ = &data;
  per_update_ = static_cast<double>(algorithm_.samples_per_update(data));
  after_step_ = after_step;
  columns_.clear();
  run_loop(train::LoopCadence{options_.steps, options_.log_every, options_.checkpoint_every, options_.keep_checkpoints,
                              options_.tensorboard},
           true, "train " + algorithm_.method());
  data_ = nullptr;
  after_step_ = {};
}

double BaselineTrainer::loop_step() {
  core::Rng rng = step_rng(options_.seed, step_);
  stats_ = algorithm_.update(*data_, rng);
  step_ += 1;
  return per_update_;
}

// The method's scalars (as the first row has them, in name order), then the throughput and wall time.
std::string BaselineTrainer::loop_header() {
  std::string header = "step";
  for (const auto& [name, value] : stats_) {
    (void)value;
    columns_.push_back(name);
    header += "," + name;
  }
  return header + ",samples_per_s,elapsed_s";
}

void BaselineTrainer::loop_row(train::MetricsLog& log, double per_s, double elapsed_s) {
  std::vector<double> values;
  for (const auto& name : columns_) {
    const auto it = stats_.find(name);
    values.push_back(it == stats_.end() ? std::nan("") : it->second);
  }
  values.push_back(per_s);
  values.push_back(elapsed_s);
  log.append_values(step_, values);
}

void BaselineTrainer::loop_save(const std::string& path) {
  save_baseline_checkpoint(path, algorithm_, BaselineCheckpoint{step_, elapsed_s(), algorithm_.method()});
}

std::string BaselineTrainer::loop_progress() const {
  char extra[64];
  const auto loss = stats_.find("loss");
  std::snprintf(extra, sizeof extra, "loss %.4f", loss == stats_.end() ? std::nan("") : loss->second);
  return extra;
}

void BaselineTrainer::loop_after_step() {
  if (after_step_) after_step_(step_, stats_);
}

}  // namespace cec::baselines
