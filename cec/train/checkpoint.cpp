// Training checkpoints.
#include "cec/train/checkpoint.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/zip_check.h"
#include "cec/dist/group.h"

namespace cec::train {

namespace {
// 2: the release's Transformer-XL block (per-block LN_pre, W1 without bias, ReLU after W2).
constexpr const char* kFormat = "cec-checkpoint-2";
// Format 1 files hold the earlier pre-norm block; their weights would load into no current model.
constexpr const char* kFormatPreRelease = "cec-checkpoint-1";
constexpr const char* kCheckpointWhat = "a checkpoint written by `cec train`";

void write_named(torch::serialize::OutputArchive& ar, const std::string& prefix,
                 const std::vector<std::pair<std::string, torch::Tensor>>& named) {
  c10::List<std::string> names;
  c10::List<torch::Tensor> tensors;
  for (const auto& [name, t] : named) {
    names.push_back(name);
    tensors.push_back(t.detach().cpu());
  }
  ar.write(prefix + "_names", c10::IValue(names));
  ar.write(prefix + "_tensors", c10::IValue(tensors));
}

template <class Dict>
std::vector<std::pair<std::string, torch::Tensor>> items(const Dict& d) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& item : d) out.emplace_back(item.key(), item.value());
  return out;
}

// Copies the stored tensors into the model's, after checking that names, shapes and dtypes agree.
void read_named(torch::serialize::InputArchive& ar, const std::string& path, const std::string& prefix,
                const std::vector<std::pair<std::string, torch::Tensor>>& targets) {
  c10::IValue names_v, tensors_v;
  ar.read(prefix + "_names", names_v);
  ar.read(prefix + "_tensors", tensors_v);
  const auto names = names_v.toList();
  const auto tensors = tensors_v.toTensorList();
  if (names.size() != targets.size() || tensors.size() != targets.size())
    fail_input(path, prefix, std::to_string(targets.size()) + " tensors for the configured policy",
               std::to_string(names.size()) + " (was the checkpoint written by another policy config?)");
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < targets.size(); ++i) {
    const std::string stored = names.get(i).toStringRef();
    const auto& [name, target] = targets[i];
    const torch::Tensor t = tensors.get(i);
    if (stored != name) fail_input(path, prefix + " #" + std::to_string(i), "'" + name + "'", "'" + stored + "'");
    if (t.sizes() != target.sizes() || t.scalar_type() != target.scalar_type()) {
      std::ostringstream e, f;
      e << name << " " << target.sizes() << " " << target.scalar_type();
      f << t.sizes() << " " << t.scalar_type();
      fail_input(path, prefix + " " + name, e.str(), f.str());
    }
    target.copy_(t);
  }
}

// A CEC checkpoint's archive from its verified bytes, its format tag checked.
torch::serialize::InputArchive archive_of(const std::string& bytes, const std::string& path) {
  torch::serialize::InputArchive ar = core::load_archive_bytes(bytes, path, kCheckpointWhat);
  c10::IValue format;
  const bool tagged = ar.try_read("format", format) && format.isString();
  if (tagged && format.toStringRef() == kFormatPreRelease)
    fail_input(path, "format", std::string(kFormat) + " (the release's Transformer-XL block)",
               std::string(kFormatPreRelease) +
                   ": a policy of the pre-release block (one LayerNorm before block 0, W1 with a bias, no ReLU "
                   "after W2) that this version cannot run; retrain it (docs/transformer_xl.md)");
  if (!tagged || format.toStringRef() != kFormat)
    fail_input(path, "format", kFormat, tagged ? format.toStringRef() : "no format tag");
  return ar;
}

torch::serialize::InputArchive open_archive(const std::string& path) { return archive_of(read_checkpoint_bytes(path), path); }

void read_model(torch::serialize::InputArchive& ar, const std::string& path, torch::nn::Module& model) {
  read_named(ar, path, "parameters", items(model.named_parameters()));
  read_named(ar, path, "buffers", items(model.named_buffers()));
}
}  // namespace

std::string read_checkpoint_bytes(const std::string& path) {
  if (!core::file_exists(path)) fail_input(path, "", "a checkpoint file", "no such file");
  return core::read_verified_archive(path, kCheckpointWhat);
}

CheckpointDigest digest_checkpoint(const std::string& path) { return digest_checkpoint_bytes(read_checkpoint_bytes(path), path); }

CheckpointDigest digest_checkpoint_bytes(const std::string& bytes, const std::string& path) {
  torch::serialize::InputArchive ar = archive_of(bytes, path);
  c10::IValue tensors_v, step_v;
  ar.read("parameters_tensors", tensors_v);
  ar.read("step", step_v);
  std::vector<torch::Tensor> tensors;
  for (const auto& t : tensors_v.toTensorList()) tensors.push_back(t);
  CheckpointDigest d;
  d.step = step_v.toInt();
  d.tensors = static_cast<int64_t>(tensors.size());
  for (const auto& t : tensors) d.values += t.numel();
  d.checksum = dist::checksum(tensors);
  return d;
}

std::string checkpoint_path(const std::string& dir, int64_t step) {
  char name[64];
  std::snprintf(name, sizeof name, "step_%08lld.pt", static_cast<long long>(step));
  return (std::filesystem::path(dir) / name).string();
}

std::vector<std::pair<int64_t, std::string>> list_checkpoints(const std::string& dir) {
  std::vector<std::pair<int64_t, std::string>> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return out;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() != 16 || name.rfind("step_", 0) != 0 || name.substr(13) != ".pt") continue;
    const std::string digits = name.substr(5, 8);
    if (digits.find_first_not_of("0123456789") != std::string::npos) continue;
    out.emplace_back(std::stoll(digits), entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void check_keep_checkpoints(int64_t keep, const std::string& where) {
  if (keep < 0) fail_input(where, "train.keep_checkpoints", "an integer >= 0 (0 = keep all)", std::to_string(keep));
}

void prune_checkpoints(const std::string& dir, int64_t keep) {
  if (keep <= 0) return;
  const auto all = list_checkpoints(dir);
  for (size_t i = 0; i + static_cast<size_t>(keep) < all.size(); ++i) std::filesystem::remove(all[i].second);
}

void require_new_run(const std::string& run_dir, const std::string& name, bool resume, const std::string& where) {
  if (!resume && !list_checkpoints((std::filesystem::path(run_dir) / "checkpoints").string()).empty())
    fail_input(where, "name", "a new run name, or --resume to continue the run",
               "'" + name + "' whose folder " + run_dir + " already holds checkpoints");
}

std::optional<std::string> latest_checkpoint(const std::string& dir) {
  const auto all = list_checkpoints(dir);
  if (all.empty()) return std::nullopt;
  return all.back().second;
}

void save_checkpoint(const std::string& path, const torch::nn::Module& model, const torch::optim::Optimizer& optimizer,
                     const CheckpointMeta& meta) {
  torch::serialize::OutputArchive ar;
  ar.write("format", c10::IValue(std::string(kFormat)));
  write_named(ar, "parameters", items(model.named_parameters()));
  write_named(ar, "buffers", items(model.named_buffers()));
  torch::serialize::OutputArchive opt_ar;
  optimizer.save(opt_ar);
  ar.write("optimizer", opt_ar);
  ar.write("step", c10::IValue(meta.step));
  ar.write("schedule_step", c10::IValue(meta.schedule_step));
  ar.write("source_state", c10::IValue(meta.source_state));
  ar.write("rng_state", c10::IValue(meta.rng_state));
  ar.write("torch_rng_state", meta.torch_rng_state.defined() ? meta.torch_rng_state : torch::empty({0}, torch::kUInt8));
  ar.write("elapsed_s", c10::IValue(meta.elapsed_s));
  core::atomic_write_archive(path, ar);
}

CheckpointMeta load_checkpoint(const std::string& path, torch::nn::Module& model, torch::optim::Optimizer* optimizer) {
  auto ar = open_archive(path);
  read_model(ar, path, model);
  CheckpointMeta meta;
  try {
    if (optimizer) {
      torch::serialize::InputArchive opt_ar;
      ar.read("optimizer", opt_ar);
      optimizer->load(opt_ar);
    }
    c10::IValue v;
    ar.read("step", v);
    meta.step = v.toInt();
    ar.read("schedule_step", v);
    meta.schedule_step = v.toInt();
    ar.read("source_state", v);
    meta.source_state = v.toStringRef();
    ar.read("rng_state", v);
    meta.rng_state = v.toStringRef();
    ar.read("torch_rng_state", meta.torch_rng_state);
    ar.read("elapsed_s", v);
    meta.elapsed_s = v.toDouble();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    fail_input(path, "optimizer/state", "a complete checkpoint", std::string("a damaged one (") + e.what() + ")");
  }
  // Loaded values may live on the CPU; keep the optimiser state next to the parameters.
  if (optimizer) {
    for (auto& [key, state] : optimizer->state()) {
      (void)key;
      if (auto* s = dynamic_cast<torch::optim::AdamWParamState*>(state.get())) {
        const auto device = model.parameters().empty() ? torch::Device(torch::kCPU) : model.parameters()[0].device();
        if (s->exp_avg().defined()) s->exp_avg(s->exp_avg().to(device));
        if (s->exp_avg_sq().defined()) s->exp_avg_sq(s->exp_avg_sq().to(device));
        if (s->max_exp_avg_sq().defined()) s->max_exp_avg_sq(s->max_exp_avg_sq().to(device));
      }
    }
  }
  return meta;
}

void load_model_weights(const std::string& path, torch::nn::Module& model) {
  auto ar = open_archive(path);
  read_model(ar, path, model);
}

}  // namespace cec::train
