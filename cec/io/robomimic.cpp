// RoboMimic HDF5 reader and writer: robomimic's published dataset layout, validated where it enters.
#include "cec/io/robomimic.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <set>

#include <spdlog/spdlog.h>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/non_finite.h"
#include "cec/io/h5.h"

namespace fs = std::filesystem;

namespace cec::io {

namespace {

bool is_image(const core::ArraySpec& s) { return s.dtype == core::DType::kUInt8 && s.shape.size() == 3; }

// Demo number of "demo_N", or -1.
int64_t demo_number(const std::string& name) {
  static const std::regex re(R"(demo_(\d+))");
  std::smatch m;
  if (!std::regex_match(name, m, re) || m[1].length() > 15) return -1;
  return std::stoll(m[1]);
}

void require_finite(const std::string& where, const std::string& key, const torch::Tensor& t, int64_t offset = 0) {
  if (const core::NonFinite bad = core::first_non_finite(t)) {
    fail_input(where, key, "finite values",
               "NaN or inf at step " + std::to_string(bad.step + offset) + ", element " + std::to_string(bad.element));
  }
}

void require_unit_range(const std::string& where, const std::string& key, const torch::Tensor& a_na) {
  // float32 round trips of clipped actions may land a hair outside; anything beyond is an error.
  constexpr double kTol = 1e-6;
  torch::Tensor bad = a_na.abs().gt(1.0 + kTol);
  if (!bad.any().item<bool>()) return;
  torch::Tensor nz = bad.nonzero()[0];
  const int64_t s = nz[0].item<int64_t>(), c = nz[1].item<int64_t>();
  char value[64];
  std::snprintf(value, sizeof value, "%.6g", a_na[s][c].item<double>());
  fail_input(where, key, "actions in [-1, 1]",
             std::string(value) + " at step " + std::to_string(s) + ", dimension " + std::to_string(c));
}

std::string list(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
struct RoboMimicReader::Impl {
  h5::File file;
  std::map<std::string, size_t> demo_index;
};

RoboMimicReader::RoboMimicReader(const std::string& path) : path_(path), impl_(std::make_unique<Impl>()) {
  h5::require_threadsafe(path);
  impl_->file = h5::open_file(path);
  const h5::File& f = impl_->file;
  h5::Handle data = h5::open_group(f, "/data");
  total_ = h5::read_attr_int(f, data, "/data", "total");
  env_args_ = h5::read_attr_string(f, data, "/data", "env_args");
  if (env_args_.find('{') == std::string::npos) {
    fail_input(path, "/data attribute env_args", "a JSON object", "'" + env_args_.substr(0, 40) + "'");
  }
  for (const auto& name : h5::children(f, "/data")) {
    const int64_t n = demo_number(name);
    if (n < 0 || !h5::is_group(f.id, "/data/" + name)) continue;
    demos_.push_back({name, n, 0, false});
  }
  if (demos_.empty()) fail_input(path, "/data", "groups demo_N", "no demos");
  std::sort(demos_.begin(), demos_.end(), [](const auto& a, const auto& b) { return a.number < b.number; });
  int64_t sum = 0;
  for (size_t d = 0; d < demos_.size(); ++d) {
    RoboMimicDemoInfo& info = demos_[d];
    impl_->demo_index[info.name] = d;
    const std::string g = "/data/" + info.name;
    h5::Handle group = h5::open_group(f, g);
    info.num_samples = h5::read_attr_int(f, group, g, "num_samples");
    if (info.num_samples <= 0) {
      fail_input(path, g + " attribute num_samples", "an episode of length > 0", std::to_string(info.num_samples));
    }
    info.has_model_file = h5::has_attr(group, "model_file");
    sum += info.num_samples;
    const std::string N = std::to_string(info.num_samples);
    auto desc = [&](const std::string& p) {
      h5::Handle dset = h5::open_dataset(f, p);
      return h5::describe(f, dset, p);
    };
    const h5::DatasetDesc a = desc(g + "/actions");
    if (!a.dtype || !core::is_float(*a.dtype) || a.dims.size() != 2 || a.dims[0] != info.num_samples ||
        (action_dim_ > 0 && a.dims[1] != action_dim_)) {
      fail_input(path, g + "/actions",
                 "float64 [" + N + "," + (action_dim_ > 0 ? std::to_string(action_dim_) : std::string("7")) + "]",
                 a.type_name + " " + core::shape_str(a.dims));
    }
    action_dim_ = a.dims[1];
    for (const std::string name : {"rewards", "dones"}) {
      const h5::DatasetDesc r = desc(g + "/" + name);
      if (!r.dtype || r.dims != std::vector<int64_t>{info.num_samples}) {
        fail_input(path, g + "/" + name, "numbers [" + N + "]", r.type_name + " " + core::shape_str(r.dims));
      }
    }
    if (h5::exists(f.id, g + "/states")) {
      const h5::DatasetDesc s = desc(g + "/states");
      if (!s.dtype || !core::is_float(*s.dtype) || s.dims.size() != 2 || s.dims[0] != info.num_samples) {
        fail_input(path, g + "/states", "float64 [" + N + ",D]", s.type_name + " " + core::shape_str(s.dims));
      }
    }
    for (const std::string group_name : {"obs", "next_obs"}) {
      const std::string og = g + "/" + group_name;
      if (group_name == "next_obs" && !h5::exists(f.id, og)) continue;
      for (const auto& key : h5::children(f, og)) {
        const std::string p = og + "/" + key;
        const h5::DatasetDesc o = desc(p);
        const core::ArraySpec spec = o.per_step();
        const bool image = o.dtype == torch::kUInt8 && o.dims.size() == 4;
        const bool lowdim = o.dtype && core::is_float(*o.dtype) && !o.dims.empty();
        if ((!image && !lowdim) || o.dims[0] != info.num_samples) {
          fail_input(path, p, "float64 low-dim [" + N + ",D] or uint8 image [" + N + ",H,W,3]",
                     o.type_name + " " + core::shape_str(o.dims));
        }
        auto known = obs_specs_.find(key);
        if (known != obs_specs_.end() && known->second != spec) {
          fail_input(path, p, "[" + N + "] x " + known->second.str() + " as in the first demo",
                     o.type_name + " " + core::shape_str(o.dims));
        }
        if (d == 0 && group_name == "obs") obs_specs_[key] = spec;
      }
    }
  }
  if (sum != total_) {
    fail_input(path, "/data attribute total", std::to_string(sum) + " (the sum of num_samples)", std::to_string(total_));
  }
}

RoboMimicReader::~RoboMimicReader() = default;

const RoboMimicDemoInfo& RoboMimicReader::demo(const std::string& name) const {
  auto it = impl_->demo_index.find(name);
  if (it == impl_->demo_index.end()) {
    fail_input(path_, "/data/" + name, "a demo of the file (demo_" + std::to_string(demos_.front().number) +
                                           " .. demo_" + std::to_string(demos_.back().number) + ")",
               "missing");
  }
  return demos_[it->second];
}

std::vector<std::string> RoboMimicReader::filter_keys() const {
  if (!h5::is_group(impl_->file.id, "/mask")) return {};
  return h5::children(impl_->file, "/mask");
}

std::vector<std::string> RoboMimicReader::filter(const std::string& key) const {
  const std::string p = "/mask/" + key;
  if (!h5::is_dataset(impl_->file.id, p)) {
    fail_input(path_, p, "a filter key (one of: " + list(filter_keys()) + ")", "missing");
  }
  std::vector<std::string> names = h5::read_strings(impl_->file, p);
  if (names.empty()) fail_input(path_, p, "a non-empty list of demo names", "an empty filter key");
  std::set<std::string> seen;
  std::vector<std::string> out;
  for (const auto& n : names) {
    if (!impl_->demo_index.count(n)) fail_input(path_, p, "names of demos in /data", "'" + n + "'");
    if (seen.insert(n).second) out.push_back(n);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return demo_number(a) < demo_number(b); });
  return out;
}

torch::Tensor RoboMimicReader::read_obs(const std::string& demo_name, const std::string& key, int64_t begin,
                                        int64_t end, const RoboMimicReadOptions& options) const {
  const RoboMimicDemoInfo& info = demo(demo_name);
  const std::string g = "/data/" + demo_name + (options.next_obs ? "/next_obs" : "/obs");
  const std::string p = g + "/" + key;
  if (!h5::is_dataset(impl_->file.id, p)) {
    std::vector<std::string> keys;
    for (const auto& [k, s] : obs_specs_) keys.push_back(k);
    fail_input(path_, p, "an observation key (one of: " + list(keys) + ")", "missing");
  }
  if (end < 0) end = info.num_samples;
  check(begin >= 0 && begin <= end && end <= info.num_samples,
        path_ + ": " + p + ": steps [" + std::to_string(begin) + ", " + std::to_string(end) + ") outside the demo");
  torch::Tensor t = h5::read_rows(impl_->file, p, begin, end);
  if (core::is_float(t.scalar_type())) {
    require_finite(path_, p, t, begin);
    if (options.lowdim_float32) t = t.to(torch::kFloat32);
  } else if (options.image_chw && t.dim() == 4) {
    t = t.permute({0, 3, 1, 2}).contiguous();
  }
  return t;
}

torch::Tensor RoboMimicReader::read_actions(const std::string& demo_name) const {
  demo(demo_name);
  const std::string p = "/data/" + demo_name + "/actions";
  torch::Tensor a = h5::read_rows(impl_->file, p, 0, -1, torch::kFloat64);
  require_finite(path_, p, a);
  require_unit_range(path_, p, a);
  return a;
}

torch::Tensor RoboMimicReader::read_rewards(const std::string& demo_name) const {
  demo(demo_name);
  const std::string p = "/data/" + demo_name + "/rewards";
  torch::Tensor r = h5::read_rows(impl_->file, p, 0, -1, torch::kFloat64);
  require_finite(path_, p, r);
  return r;
}

torch::Tensor RoboMimicReader::read_dones(const std::string& demo_name) const {
  demo(demo_name);
  return h5::read_rows(impl_->file, "/data/" + demo_name + "/dones", 0, -1, torch::kInt64);
}

RoboMimicDemo RoboMimicReader::read_demo(const std::string& demo_name, const std::vector<std::string>& keys,
                                         const RoboMimicReadOptions& options) const {
  const RoboMimicDemoInfo& info = demo(demo_name);
  const std::string g = "/data/" + demo_name;
  std::vector<std::string> wanted = keys;
  if (wanted.empty()) {
    for (const auto& [k, s] : obs_specs_) wanted.push_back(k);
  }
  RoboMimicDemo d;
  RoboMimicReadOptions obs_opts = options;
  obs_opts.next_obs = false;
  for (const auto& k : wanted) d.obs[k] = read_obs(demo_name, k, 0, -1, obs_opts);
  if (options.next_obs) {
    obs_opts.next_obs = true;
    for (const auto& k : wanted) d.next_obs[k] = read_obs(demo_name, k, 0, -1, obs_opts);
  }
  d.actions = read_actions(demo_name);
  d.rewards = read_rewards(demo_name);
  d.dones = read_dones(demo_name);
  if (h5::is_dataset(impl_->file.id, g + "/states")) {
    d.states = h5::read_rows(impl_->file, g + "/states", 0, -1, torch::kFloat64);
  }
  if (info.has_model_file) d.model_file = model_file(demo_name);
  return d;
}

std::string RoboMimicReader::model_file(const std::string& demo_name) const {
  demo(demo_name);
  const std::string g = "/data/" + demo_name;
  h5::Handle group = h5::open_group(impl_->file, g);
  if (!h5::has_attr(group, "model_file")) return "";
  return h5::read_attr_string(impl_->file, group, g, "model_file");
}

// ---------------------------------------------------------------------------------------------
struct RoboMimicWriter::Impl {
  std::string path, tmp;
  RoboMimicWriterOptions options;
  h5::File file;
  std::vector<std::string> names;
  std::set<std::string> name_set;
  std::map<std::string, core::ArraySpec> obs_specs;
  int64_t total = 0, action_dim = 0;
  bool closed = false;
};

RoboMimicWriter::RoboMimicWriter(const std::string& path, const std::string& env_args_json,
                                 RoboMimicWriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->tmp = path + ".tmp";
  impl_->options = options;
  if (env_args_json.find('{') == std::string::npos) {
    fail_input(path, "/data attribute env_args", "a JSON object", "'" + env_args_json.substr(0, 40) + "'");
  }
  impl_->file = h5::create_file(impl_->tmp, false);
  h5::Handle data = h5::create_group(impl_->file, "/data");
  h5::write_attr(impl_->file, data, "env_args", env_args_json);
}

RoboMimicWriter::~RoboMimicWriter() {
  if (impl_->closed) return;
  impl_->file.id.reset();
  std::error_code ec;
  fs::remove(impl_->tmp, ec);
}

int64_t RoboMimicWriter::num_demos() const { return static_cast<int64_t>(impl_->names.size()); }

std::string RoboMimicWriter::add_demo(const RoboMimicDemo& demo) {
  Impl& m = *impl_;
  check(!m.closed, m.path + ": add_demo after close()");
  const std::string name = "demo_" + std::to_string(m.options.first_demo + num_demos());
  const std::string& where = m.path;
  const torch::Tensor& a = demo.actions;
  if (!a.defined() || a.dim() != 2 || !core::is_float(a.scalar_type()) || (m.action_dim > 0 && a.size(1) != m.action_dim)) {
    fail_input(where, name + "/actions", "float64 [N," + std::to_string(m.action_dim > 0 ? m.action_dim : 7) + "]",
               core::tensor_desc(a));
  }
  const int64_t N = a.size(0);
  if (N == 0) fail_input(where, name, "an episode of length > 0", "length 0");
  const std::string Ns = std::to_string(N);
  const torch::Tensor actions = a.to(torch::kFloat64).contiguous();
  require_finite(where, name + "/actions", actions);
  require_unit_range(where, name + "/actions", actions);
  if (!demo.rewards.defined() || demo.rewards.dim() != 1 || demo.rewards.size(0) != N) {
    fail_input(where, name + "/rewards", "float64 [" + Ns + "]", core::tensor_desc(demo.rewards));
  }
  const torch::Tensor rewards = demo.rewards.to(torch::kFloat64).contiguous();
  require_finite(where, name + "/rewards", rewards);
  if (!demo.dones.defined() || demo.dones.dim() != 1 || demo.dones.size(0) != N) {
    fail_input(where, name + "/dones", "int64 [" + Ns + "]", core::tensor_desc(demo.dones));
  }
  if (demo.states.defined() && (demo.states.dim() != 2 || demo.states.size(0) != N || !core::is_float(demo.states.scalar_type()))) {
    fail_input(where, name + "/states", "float64 [" + Ns + ",D]", core::tensor_desc(demo.states));
  }
  if (demo.obs.empty()) fail_input(where, name + "/obs", "at least one observation key", "none");
  auto check_obs = [&](const std::string& group, const std::map<std::string, torch::Tensor>& obs) {
    for (const auto& [key, t] : obs) {
      const std::string k = name + "/" + group + "/" + key;
      const bool image = t.defined() && t.scalar_type() == torch::kUInt8 && t.dim() == 4;
      const bool lowdim = t.defined() && core::is_float(t.scalar_type()) && t.dim() >= 1;
      if (key.empty() || key.find('/') != std::string::npos || (!image && !lowdim) || t.size(0) != N) {
        fail_input(where, k, "float low-dim [" + Ns + ",D] or uint8 image [" + Ns + ",H,W,3]", core::tensor_desc(t));
      }
      require_finite(where, k, t);
      core::ArraySpec spec{image ? core::DType::kUInt8 : core::DType::kFloat64, std::vector<int64_t>(t.sizes().begin() + 1, t.sizes().end())};
      auto [it, inserted] = m.obs_specs.emplace(key, spec);
      if (!inserted && it->second != spec) {
        fail_input(where, k, "[" + Ns + "] x " + it->second.str() + " as in earlier demos", core::tensor_desc(t));
      }
    }
  };
  if (!m.names.empty()) {
    // robomimic's dataset class reads the same keys from every demo.
    std::vector<std::string> want, got;
    for (const auto& [k, s] : m.obs_specs) want.push_back(k);
    for (const auto& [k, t] : demo.obs) got.push_back(k);
    if (want != got) fail_input(where, name + "/obs", "the keys of earlier demos (" + list(want) + ")", list(got));
  }
  check_obs("obs", demo.obs);
  check_obs("next_obs", demo.next_obs);
  for (const auto& [key, t] : demo.next_obs) {
    if (!demo.obs.count(key)) fail_input(where, name + "/next_obs/" + key, "a key also in obs", "a key only in next_obs");
  }

  const std::string g = "/data/" + name;
  h5::Handle group = h5::create_group(m.file, g);
  h5::write_attr(m.file, group, "num_samples", N);
  if (!demo.model_file.empty()) h5::write_attr(m.file, group, "model_file", demo.model_file);
  h5::write_dataset(m.file, g + "/actions", actions);
  h5::write_dataset(m.file, g + "/rewards", rewards);
  h5::write_dataset(m.file, g + "/dones", demo.dones.to(torch::kInt64));
  if (demo.states.defined()) h5::write_dataset(m.file, g + "/states", demo.states.to(torch::kFloat64));
  h5::WriteOptions image_opts;
  image_opts.deflate_level = m.options.deflate_level;
  image_opts.chunked = true;
  for (const std::string group_name : {"obs", "next_obs"}) {
    for (const auto& [key, t] : group_name == "obs" ? demo.obs : demo.next_obs) {
      const std::string p = g + "/" + group_name + "/" + key;
      if (t.scalar_type() == torch::kUInt8) {
        h5::write_dataset(m.file, p, t, image_opts);
      } else {
        h5::write_dataset(m.file, p, t.to(torch::kFloat64));
      }
    }
  }
  m.action_dim = a.size(1);
  m.total += N;
  m.names.push_back(name);
  m.name_set.insert(name);
  return name;
}

void RoboMimicWriter::add_filter_key(const std::string& key, const std::vector<std::string>& demos) {
  Impl& m = *impl_;
  check(!m.closed, m.path + ": add_filter_key after close()");
  const std::string p = "/mask/" + key;
  if (key.empty() || key.find('/') != std::string::npos) fail_input(m.path, p, "a key name without '/'", "'" + key + "'");
  if (demos.empty()) fail_input(m.path, p, "a non-empty list of demo names", "an empty filter key");
  if (h5::exists(m.file.id, p)) fail_input(m.path, p, "a new filter key", "one already written");
  for (const auto& d : demos) {
    if (!m.name_set.count(d)) fail_input(m.path, p, "names of demos written so far", "'" + d + "'");
  }
  h5::write_fixed_strings(m.file, p, demos);
}

void RoboMimicWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  h5::Handle data = h5::open_group(m.file, "/data");
  h5::write_attr(m.file, data, "total", m.total);
  data.reset();
  h5::close_file(m.file);
  core::fsync_path(m.tmp);
  std::error_code ec;
  fs::rename(m.tmp, m.path, ec);
  if (ec) throw Error(m.path + ": cannot rename " + m.tmp + " into place: " + ec.message());
  const fs::path dir = fs::path(m.path).parent_path();
  core::fsync_path(dir.empty() ? "." : dir.string());
  m.closed = true;
}

bool is_robomimic_file(const std::string& path) {
  h5::init();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    return false;
  }
  h5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, h5::file_access()));
  if (!f.valid()) {
    H5Eclear2(H5E_DEFAULT);
    return false;
  }
  return h5::is_group(f, "/data");
}

}  // namespace cec::io
