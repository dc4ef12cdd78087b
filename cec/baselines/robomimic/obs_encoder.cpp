// RoboMimic observation encoder, obs-conditioned MLPs, target updates and checkpoint entries.
#include "cec/baselines/robomimic/obs_encoder.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "cec/core/error.h"

namespace cec::baselines::robomimic {

std::vector<core::ObsSpec> lift_low_dim_observations() {
  return {{"object", {10}, core::DType::kFloat32},
          {"robot0_eef_pos", {3}, core::DType::kFloat32},
          {"robot0_eef_quat", {4}, core::DType::kFloat32},
          {"robot0_gripper_qpos", {2}, core::DType::kFloat32}};
}

void validate(const RoboObsEncoderOptions& options, const std::string& where) {
  if (options.observations.empty()) fail_input(where, "observations", "at least one observation key", "none");
  std::set<std::string> seen;
  for (const auto& k : options.observations) {
    const std::string key = "observations['" + k.key + "']";
    if (k.key.empty()) fail_input(where, "observations", "non-empty key names", "an empty key");
    if (!seen.insert(k.key).second) fail_input(where, key, "each key once", "a duplicate");
    if (k.dtype != core::DType::kUInt8 && k.dtype != core::DType::kFloat32)
      fail_input(where, key + ".dtype", "uint8 or float32", core::dtype_name(k.dtype));
    if (!k.is_image() && !k.is_low_dim())
      fail_input(where, key + ".shape", "[C, H, W] (camera) or [D] (low-dim)", c10::str(torch::IntArrayRef(k.shape)));
    for (auto s : k.shape)
      if (s < 1) fail_input(where, key + ".shape", "positive sizes", c10::str(torch::IntArrayRef(k.shape)));
  }
}

void require_int(const std::string& where, const std::string& key, int64_t value, int64_t min) {
  if (value < min) fail_input(where, key, "an integer >= " + std::to_string(min), std::to_string(value));
}

void require_real(const std::string& where, const std::string& key, double value, double min, double max,
                  bool min_open) {
  const bool ok = std::isfinite(value) && (min_open ? value > min : value >= min) && value <= max;
  if (!ok)
    fail_input(where, key, std::string("a number in ") + (min_open ? "(" : "[") + c10::str(min) + ", " + c10::str(max) + "]",
               c10::str(value));
}

void require_widths(const std::string& where, const std::string& key, const std::vector<int64_t>& widths) {
  for (auto w : widths)
    if (w < 1) fail_input(where, key, "layer widths >= 1", c10::str(torch::IntArrayRef(widths)));
}

RoboObsEncoderImpl::RoboObsEncoderImpl(const RoboObsEncoderOptions& options) : options_(options) {
  validate(options_, "RoboObsEncoder");
  std::vector<core::ObsSpec> low_dim, cameras;
  for (const auto& k : options_.observations) (k.is_image() ? cameras : low_dim).push_back(k);
  std::sort(cameras.begin(), cameras.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
  for (const auto& k : cameras) {
    auto o = options_.camera;
    o.in_shape(k.shape);
    cameras_.push_back(register_module("camera_" + k.key, models::ResNetSpatialSoftmax(o)));
    camera_keys_.push_back(k.key);
    out_dim_ += cameras_.back()->out_dim();
  }
  if (!low_dim.empty()) {
    low_dim_ = register_module("low_dim", models::LowDimConcat(low_dim));
    out_dim_ += low_dim_->out_dim();
  }
}

torch::Tensor RoboObsEncoderImpl::forward(const ObsMap& obs, core::Rng* rng) {
  const char* where = "RoboObsEncoder";
  std::vector<int64_t> lead;
  bool have_lead = false;
  // The key's tensor with its leading dims flattened to one: [N, per-key shape].
  auto flat = [&](const core::ObsSpec& k) {
    const std::string key = "obs['" + k.key + "']";
    const auto it = obs.find(k.key);
    const std::string want = "[N..., " + c10::str(torch::IntArrayRef(k.shape)) + "] " + core::dtype_name(k.dtype);
    if (it == obs.end() || !it->second.defined()) fail_input(where, key, "a " + want + " tensor", "no such key");
    const auto& x = it->second;
    const int64_t n_lead = x.dim() - static_cast<int64_t>(k.shape.size());
    if (n_lead < 1 || x.sizes().slice(n_lead) != torch::IntArrayRef(k.shape))
      fail_input(where, key, "shape " + want, c10::str(x.sizes()));
    if (k.is_image() && k.dtype == core::DType::kUInt8 && x.scalar_type() != torch::kUInt8)
      fail_input(where, key, "dtype uint8", std::string(c10::toString(x.scalar_type())));
    const auto x_lead = x.sizes().slice(0, n_lead).vec();
    if (have_lead && x_lead != lead)
      fail_input(where, key, "the leading dims " + c10::str(torch::IntArrayRef(lead)) + " of the other keys",
                 c10::str(torch::IntArrayRef(x_lead)));
    lead = x_lead;
    have_lead = true;
    std::vector<int64_t> shape{-1};
    shape.insert(shape.end(), k.shape.begin(), k.shape.end());
    return x.reshape(shape);
  };

  std::vector<torch::Tensor> feats;
  for (size_t i = 0; i < camera_keys_.size(); ++i) {
    const auto& spec = *std::find_if(options_.observations.begin(), options_.observations.end(),
                                     [&](const auto& k) { return k.key == camera_keys_[i]; });
    feats.push_back(cameras_[i]->forward(flat(spec), rng));
  }
  if (low_dim_) {
    ObsMap low;  // LowDimConcat reads [B, T, D]: one step per row
    for (const auto& k : low_dim_->keys()) low[k.key] = flat(k).unsqueeze(1);
    feats.push_back(low_dim_->forward(low).squeeze(1));
  }
  auto out_shape = lead;
  out_shape.push_back(out_dim_);
  return torch::cat(feats, -1).reshape(out_shape);
}

ObsMlpImpl::ObsMlpImpl(const RoboObsEncoderOptions& encoder, int64_t extra_dim, std::vector<int64_t> hidden,
                       int64_t out_dim)
    : extra_dim_(extra_dim), out_dim_(out_dim) {
  check(extra_dim >= 0 && out_dim >= 1, "ObsMlp: extra_dim must be >= 0 and out_dim >= 1");
  encoder_ = register_module("encoder", RoboObsEncoder(encoder));
  int64_t in = encoder_->out_dim() + extra_dim;
  hidden.push_back(out_dim);
  for (size_t i = 0; i < hidden.size(); ++i) {
    check(hidden[i] >= 1, "ObsMlp: layer widths must be >= 1");
    linears_.push_back(register_module("linear" + std::to_string(i), torch::nn::Linear(in, hidden[i])));
    in = hidden[i];
  }
}

torch::Tensor ObsMlpImpl::forward(const ObsMap& obs, const torch::Tensor& extra, core::Rng* rng) {
  auto h = encoder_->forward(obs, rng);
  if (extra_dim_ > 0) {
    if (!extra.defined() || extra.dim() != 2 || extra.size(0) != h.size(0) || extra.size(1) != extra_dim_)
      fail_input("ObsMlp", "extra input", "[" + std::to_string(h.size(0)) + ", " + std::to_string(extra_dim_) + "]",
                 extra.defined() ? c10::str(extra.sizes()) : "undefined");
    h = torch::cat({h, extra.to(torch::kFloat32)}, -1);
  }
  for (size_t i = 0; i < linears_.size(); ++i) {
    h = linears_[i]->forward(h);
    if (i + 1 < linears_.size()) h = torch::relu(h);
  }
  return h;
}

ObsMap repeat_rows(const ObsMap& obs_n, int64_t times) {
  ObsMap out;
  for (const auto& [key, x] : obs_n) out[key] = x.repeat_interleave(times, 0);
  return out;
}

void soft_update(torch::nn::Module& target, const torch::nn::Module& source, double tau) {
  torch::NoGradGuard no_grad;
  const auto t = target.parameters(), s = source.parameters();
  check(t.size() == s.size(), "soft_update: the networks differ in their parameters");
  for (size_t i = 0; i < t.size(); ++i) t[i].mul_(1.0 - tau).add_(s[i], tau);
}

void hard_copy(torch::nn::Module& target, const torch::nn::Module& source) {
  torch::NoGradGuard no_grad;
  const auto tp = target.parameters(), sp = source.parameters();
  const auto tb = target.buffers(), sb = source.buffers();
  check(tp.size() == sp.size() && tb.size() == sb.size(), "hard_copy: the networks differ in their parameters");
  for (size_t i = 0; i < tp.size(); ++i) tp[i].copy_(sp[i]);
  for (size_t i = 0; i < tb.size(); ++i) tb[i].copy_(sb[i]);
}

void write_module(torch::serialize::OutputArchive& archive, const std::string& name, const torch::nn::Module& module) {
  torch::serialize::OutputArchive sub(archive.compilation_unit());
  module.save(sub);
  archive.write(name, sub);
}

namespace {

void check_same(const torch::Tensor& read, const torch::Tensor& want, const std::string& entry) {
  if (read.sizes() != want.sizes() || read.scalar_type() != want.scalar_type())
    throw Error("checkpoint entry '" + entry + "': expected " + c10::str(want.sizes()) + " " +
                c10::toString(want.scalar_type()) + ", found " + c10::str(read.sizes()) + " " +
                c10::toString(read.scalar_type()));
}

// Module::load would silently take any shape; every tensor is checked against the network first.
void load_checked(torch::serialize::InputArchive& archive, torch::nn::Module& module, const std::string& path) {
  torch::NoGradGuard no_grad;
  for (auto& p : module.named_parameters(/*recurse=*/false)) {
    torch::Tensor t;
    if (!archive.try_read(p.key(), t)) throw Error("checkpoint entry '" + path + p.key() + "' is missing");
    check_same(t, p.value(), path + p.key());
    p.value().copy_(t);
  }
  for (auto& b : module.named_buffers(/*recurse=*/false)) {
    torch::Tensor t;
    if (!archive.try_read(b.key(), t, /*is_buffer=*/true))
      throw Error("checkpoint entry '" + path + b.key() + "' is missing");
    check_same(t, b.value(), path + b.key());
    b.value().copy_(t);
  }
  for (auto& c : module.named_children()) {
    torch::serialize::InputArchive sub;
    if (!archive.try_read(c.key(), sub)) throw Error("checkpoint entry '" + path + c.key() + "' is missing");
    load_checked(sub, *c.value(), path + c.key() + ".");
  }
}

}  // namespace

void read_module(torch::serialize::InputArchive& archive, const std::string& name, torch::nn::Module& module) {
  try {
    torch::serialize::InputArchive sub;
    if (!archive.try_read(name, sub)) throw Error("checkpoint entry '" + name + "' is missing");
    load_checked(sub, module, name + ".");
  } catch (const c10::Error& e) {
    throw Error("checkpoint entry '" + name + "': " + e.what_without_backtrace());
  }
}

void write_optimizer(torch::serialize::OutputArchive& archive, const std::string& name,
                     const torch::optim::Optimizer& optimizer) {
  torch::serialize::OutputArchive sub(archive.compilation_unit());
  optimizer.save(sub);
  archive.write(name, sub);
}

void read_optimizer(torch::serialize::InputArchive& archive, const std::string& name, torch::optim::Optimizer& optimizer) {
  try {
    torch::serialize::InputArchive sub;
    if (!archive.try_read(name, sub)) throw Error("checkpoint entry '" + name + "' is missing");
    optimizer.load(sub);
  } catch (const c10::Error& e) {
    throw Error("checkpoint entry '" + name + "': " + e.what_without_backtrace());
  }
}

void read_tensor(torch::serialize::InputArchive& archive, const std::string& name, torch::Tensor& into) {
  try {
    torch::Tensor t;
    if (!archive.try_read(name, t)) throw Error("checkpoint entry '" + name + "' is missing");
    check_same(t, into, name);
    torch::NoGradGuard no_grad;
    into.copy_(t);
  } catch (const c10::Error& e) {
    throw Error("checkpoint entry '" + name + "': " + e.what_without_backtrace());
  }
}

void check_finite(const torch::Tensor& loss, const std::string& name, const std::string& where) {
  if (!torch::isfinite(loss.detach()).all().item<bool>())
    throw Error(where + ": non-finite " + name + " (first value " +
                std::to_string(loss.detach().flatten()[0].item<double>()) + "); that network was not stepped");
}

}  // namespace cec::baselines::robomimic
