// The episode store: validation, crash-safe commits (one file per episode, renamed into place,
// merged into segment files), and the lazy reader. Layout and guarantees: docs/formats.md.
#include "cec/io/episode_store.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cinttypes>
#include <cstring>
#include <filesystem>
#include <regex>
#include <set>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/io/h5.h"

namespace fs = std::filesystem;

namespace cec::io {

namespace {

const char* const kMarker = "cec_episode_store";
const char* const kLock = "writer.lock";
const std::set<std::string> kReserved = {"task",   "difficulty", "stage_update", "stage_frames",
                                         "return", "success",    "length",       "seed"};

std::string ep_name(int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%08" PRId64, index);
  return buf;
}
std::string group_path(int64_t index) { return "/episodes/" + ep_name(index); }
std::string loose_file(int64_t index) { return "ep-" + ep_name(index) + ".h5"; }
std::string segment_file(int64_t first, int64_t last) {
  return "seg-" + ep_name(first) + "-" + ep_name(last) + ".h5";
}

// The committed files of a store as found in its folder.
struct Listing {
  struct Segment {
    int64_t first, last;
    std::string file;
  };
  std::vector<Segment> segments;         // sorted by first
  std::map<int64_t, std::string> loose;  // index -> file, only those not covered by a segment
  std::vector<std::string> covered;      // loose files already merged into a segment
  std::vector<std::string> temporary;    // *.tmp leftovers of a killed writer
  int64_t count = 0;                     // episodes 0..count-1
};

Listing scan(const std::string& dir) {
  static const std::regex seg_re(R"(seg-(\d{8})-(\d{8})\.h5)");
  static const std::regex ep_re(R"(ep-(\d{8})\.h5)");
  Listing l;
  std::map<int64_t, std::string> loose;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    std::smatch m;
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0) {
      l.temporary.push_back(entry.path().string());
    } else if (std::regex_match(name, m, seg_re)) {
      l.segments.push_back({std::stoll(m[1]), std::stoll(m[2]), entry.path().string()});
    } else if (std::regex_match(name, m, ep_re)) {
      loose[std::stoll(m[1])] = entry.path().string();
    }
  }
  if (ec) fail_input(dir, "", "a readable store folder", ec.message());
  std::sort(l.segments.begin(), l.segments.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  int64_t next = 0;
  for (const auto& s : l.segments) {
    if (s.first != next || s.last < s.first) {
      fail_input(dir, fs::path(s.file).filename().string(),
                 "segments covering consecutive episodes from " + std::to_string(next),
                 "episodes " + std::to_string(s.first) + ".." + std::to_string(s.last) +
                     " (files were removed or copied in by hand)");
    }
    next = s.last + 1;
  }
  for (const auto& [index, file] : loose) {
    if (index < next) {
      l.covered.push_back(file);
    } else {
      l.loose[index] = file;
    }
  }
  for (const auto& [index, file] : l.loose) {
    if (index != next) {
      fail_input(dir, "episode " + std::to_string(next), "a committed file for every episode",
                 "no file holds it (next file: " + fs::path(file).filename().string() + ")");
    }
    ++next;
  }
  l.count = next;
  return l;
}

void check_marker(const std::string& dir) {
  const std::string marker = dir + "/" + kMarker;
  const std::string text = core::read_text(marker);
  const std::string expected = "cec_episode_store " + std::to_string(kEpisodeStoreVersion);
  if (text.rfind(expected, 0) != 0) {
    fail_input(marker, "", "'" + expected + "'", "'" + text.substr(0, 40) + "'");
  }
}

bool is_float(torch::ScalarType t) { return t == torch::kFloat32 || t == torch::kFloat64 || t == torch::kFloat16; }

bool storable(torch::ScalarType t) {
  switch (t) {
    case torch::kUInt8: case torch::kInt8: case torch::kInt16: case torch::kInt32:
    case torch::kInt64: case torch::kFloat32: case torch::kFloat64: case torch::kBool:
      return true;
    default:
      return false;
  }
}

std::string tensor_desc(const torch::Tensor& t) {
  if (!t.defined()) return "nothing";
  return dtype_name(t.scalar_type()) + " " + shape_str(t.sizes().vec());
}

// The first step holding a NaN or inf, or -1.
int64_t first_non_finite(const torch::Tensor& t_steps) {
  if (!is_float(t_steps.scalar_type()) || t_steps.numel() == 0) return -1;
  torch::Tensor bad = torch::isfinite(t_steps).logical_not().reshape({t_steps.size(0), -1}).any(1);
  if (!bad.any().item<bool>()) return -1;
  return bad.nonzero()[0][0].item<int64_t>();
}

void require_finite(const std::string& where, const std::string& key, const torch::Tensor& t,
                    int64_t step_offset = 0) {
  const int64_t s = first_non_finite(t);
  if (s >= 0) fail_input(where, key, "finite values", "NaN or inf at step " + std::to_string(s + step_offset));
}

// The episode in the dtypes the store keeps, validated; errors name the store and the key.
Episode normalised(const std::string& where, int64_t index, const Episode& in) {
  const std::string ep = "episode " + std::to_string(index);
  Episode out;
  out.info = in.info;
  if (!in.rewards.defined() || in.rewards.dim() != 1 || !is_float(in.rewards.scalar_type())) {
    fail_input(where, ep + "/rewards", "float32 [T]", tensor_desc(in.rewards));
  }
  const int64_t T = in.rewards.size(0);
  if (T == 0) fail_input(where, ep, "an episode of length > 0", "length 0");
  out.rewards = in.rewards.to(torch::kFloat32).contiguous();
  require_finite(where, ep + "/rewards", out.rewards);

  const bool dones_ok = in.dones.defined() && in.dones.dim() == 1 && in.dones.size(0) == T &&
                        !is_float(in.dones.scalar_type());
  if (!dones_ok) fail_input(where, ep + "/dones", "bool [" + std::to_string(T) + "]", tensor_desc(in.dones));
  out.dones = in.dones.to(torch::kBool).contiguous();

  const torch::Tensor& a = in.actions;
  const bool discrete = a.defined() && a.dim() == 1 && a.size(0) == T && !is_float(a.scalar_type()) &&
                        a.scalar_type() != torch::kBool;
  const bool continuous = a.defined() && a.dim() == 2 && a.size(0) == T && a.size(1) > 0 &&
                          is_float(a.scalar_type());
  if (!discrete && !continuous) {
    fail_input(where, ep + "/actions",
               "int64 [" + std::to_string(T) + "] or float32 [" + std::to_string(T) + ",A]", tensor_desc(a));
  }
  out.actions = (discrete ? a.to(torch::kInt64) : a.to(torch::kFloat32)).contiguous();
  require_finite(where, ep + "/actions", out.actions);

  if (in.obs.empty()) fail_input(where, ep + "/obs", "at least one observation key", "none");
  for (const auto& [key, t] : in.obs) {
    const std::string k = ep + "/obs/" + key;
    if (key.empty() || key.find('/') != std::string::npos || key == ".") {
      fail_input(where, k, "a key name without '/'", "'" + key + "'");
    }
    if (!t.defined() || t.dim() < 1 || t.size(0) != T || !storable(t.scalar_type())) {
      fail_input(where, k, "[" + std::to_string(T) + ",...] of uint8/int/float/bool", tensor_desc(t));
    }
    require_finite(where, k, t);
    out.obs[key] = t.contiguous().cpu();
  }
  for (const auto& [key, t] : in.terminal_obs) {
    const std::string k = ep + "/terminal_obs/" + key;
    auto it = out.obs.find(key);
    if (it == out.obs.end()) fail_input(where, k, "a key also in obs", "a key only in terminal_obs");
    std::vector<int64_t> want = it->second.sizes().vec();
    want[0] = 1;
    if (!t.defined() || t.sizes().vec() != want || t.scalar_type() != it->second.scalar_type()) {
      fail_input(where, k, dtype_name(it->second.scalar_type()) + " " + shape_str(want), tensor_desc(t));
    }
    require_finite(where, k, t);
    out.terminal_obs[key] = t.contiguous().cpu();
  }
  for (const auto& [name, v] : in.info.extra) {
    if (kReserved.count(name) || name.empty()) {
      fail_input(where, ep + " attribute " + name, "an extra attribute name not among the standard ones",
                 "'" + name + "'");
    }
    if (const double* d = std::get_if<double>(&v); d && !std::isfinite(*d)) {
      fail_input(where, ep + " attribute " + name, "a finite number", std::to_string(*d));
    }
  }
  if (!std::isfinite(in.info.difficulty)) fail_input(where, ep + " attribute difficulty", "a finite number", "NaN or inf");
  if (!std::isfinite(in.info.episode_return)) fail_input(where, ep + " attribute return", "a finite number", "NaN or inf");
  out.info.index = index;
  out.info.length = T;
  return out;
}

void write_root_attrs(const h5::File& f, int64_t first, int64_t count) {
  h5::Handle root(H5Gopen2(f.id, "/", H5P_DEFAULT));
  h5::write_attr(f, root, "cec_format_version", kEpisodeStoreVersion);
  h5::write_attr(f, root, "cec_kind", std::string("episode_store"));
  h5::write_attr(f, root, "first_episode", first);
  h5::write_attr(f, root, "num_episodes", count);
}

void write_episode(const h5::File& f, const Episode& ep, const EpisodeWriterOptions& o) {
  const std::string g = group_path(ep.info.index);
  h5::Handle group = h5::create_group(f, g);
  const EpisodeInfo& i = ep.info;
  h5::write_attr(f, group, "task", i.task);
  h5::write_attr(f, group, "difficulty", i.difficulty);
  h5::write_attr(f, group, "stage_update", i.stage_update);
  h5::write_attr(f, group, "stage_frames", i.stage_frames);
  h5::write_attr(f, group, "return", i.episode_return);
  h5::write_attr(f, group, "success", static_cast<int64_t>(i.success ? 1 : 0));
  h5::write_attr(f, group, "length", i.length);
  h5::write_attr(f, group, "seed", i.seed);
  for (const auto& kv : i.extra) {
    const std::string& name = kv.first;  // (a structured binding cannot be captured before C++20)
    std::visit([&](const auto& x) { h5::write_attr(f, group, name, x); }, kv.second);
  }
  h5::WriteOptions w;
  w.deflate_level = o.deflate_level;
  w.chunked = true;
  w.fletcher32 = true;
  w.chunk_bytes = o.chunk_bytes;
  for (const auto& [key, t] : ep.obs) h5::write_dataset(f, g + "/obs/" + key, t, w);
  for (const auto& [key, t] : ep.terminal_obs) h5::write_dataset(f, g + "/terminal_obs/" + key, t, w);
  h5::write_dataset(f, g + "/actions", ep.actions, w);
  h5::write_dataset(f, g + "/rewards", ep.rewards, w);
  h5::write_dataset(f, g + "/dones", ep.dones, w);
}

// Writes through `write` into PATH.tmp, then renames it over PATH (fsyncing file and folder first
// when durable): PATH is either absent or complete.
void commit_file(const std::string& path, bool durable, const std::function<void(const std::string&)>& write) {
  if (durable) {
    core::atomic_write(path, write);
    return;
  }
  write(path + ".tmp");
  std::error_code ec;
  fs::rename(path + ".tmp", path, ec);
  if (ec) throw Error(path + ": cannot rename into place: " + ec.message());
}

}  // namespace

// ---------------------------------------------------------------------------------------------
void EpisodeBuffer::add_step(const std::map<std::string, torch::Tensor>& obs_t, const torch::Tensor& action,
                             double reward, bool done) {
  if (!rewards_.empty()) {
    check(obs_t.size() == obs_.size(), "EpisodeBuffer::add_step: observation keys changed within an episode");
  }
  for (const auto& [key, t] : obs_t) obs_[key].push_back(t.detach().cpu().clone());
  actions_.push_back(action.detach().cpu().clone());
  rewards_.push_back(static_cast<float>(reward));
  dones_.push_back(done);
}

Episode EpisodeBuffer::take(EpisodeInfo info, std::map<std::string, torch::Tensor> terminal_obs) {
  Episode ep;
  for (auto& [key, steps] : obs_) ep.obs[key] = torch::stack(steps);
  if (!actions_.empty()) ep.actions = torch::stack(actions_);
  ep.rewards = torch::tensor(rewards_, torch::kFloat32);
  ep.dones = torch::empty({static_cast<int64_t>(dones_.size())}, torch::kBool);
  for (size_t t = 0; t < dones_.size(); ++t) ep.dones[static_cast<int64_t>(t)] = static_cast<bool>(dones_[t]);
  info.length = size();
  ep.info = std::move(info);
  ep.terminal_obs = std::move(terminal_obs);
  clear();
  return ep;
}

void EpisodeBuffer::clear() {
  obs_.clear();
  actions_.clear();
  rewards_.clear();
  dones_.clear();
}

// ---------------------------------------------------------------------------------------------
EpisodeWriter::EpisodeWriter(const std::string& path, EpisodeWriterOptions options)
    : path_(path), options_(options) {
  h5::init();
  check(options_.segment_episodes >= 1, "EpisodeWriterOptions::segment_episodes must be >= 1");
  check(options_.deflate_level >= 0 && options_.deflate_level <= 9, "EpisodeWriterOptions::deflate_level must be in 0..9");
  if (fs::exists(path) && !fs::is_directory(path)) {
    fail_input(path, "", "an episode store folder (or a new path)", "an existing file");
  }
  core::ensure_dir(path);
  const std::string marker = path + "/" + kMarker;
  if (!fs::exists(marker)) {
    if (!fs::is_empty(path)) fail_input(path, "", "an empty folder or an episode store", "a folder with other files");
    core::atomic_write_text(marker, "cec_episode_store " + std::to_string(kEpisodeStoreVersion) + "\n");
  }
  check_marker(path);
  // One writer per store; the lock dies with its process, so a killed writer never blocks resume.
  lock_fd_ = ::open((path + "/" + kLock).c_str(), O_RDWR | O_CREAT, 0644);
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string why = std::strerror(errno);
    if (lock_fd_ >= 0) ::close(lock_fd_);
    lock_fd_ = -1;
    throw Error(path + ": another writer holds the store (" + why + ")");
  }
  const Listing l = scan(path);
  for (const auto& f : l.temporary) fs::remove(f);
  for (const auto& f : l.covered) fs::remove(f);
  for (const auto& [index, file] : l.loose) loose_.push_back(index);
  next_index_ = l.count;
  if (!l.temporary.empty() || !l.covered.empty()) core::fsync_path(path);
}

EpisodeWriter::~EpisodeWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    spdlog::error("episode store {}: {}", path_, e.what());
  }
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

int64_t EpisodeWriter::append(const Episode& episode) {
  const int64_t index = next_index_;
  const Episode ep = normalised(path_, index, episode);
  commit_file(path_ + "/" + loose_file(index), options_.fsync, [&](const std::string& tmp) {
    h5::File f = h5::create_file(tmp, true);
    write_root_attrs(f, index, 1);
    write_episode(f, ep, options_);
    h5::close_file(f);
  });
  ++next_index_;
  loose_.push_back(index);
  if (static_cast<int64_t>(loose_.size()) >= options_.segment_episodes) compact();
  return index;
}

void EpisodeWriter::close() {
  if (!loose_.empty()) compact();
}

void EpisodeWriter::compact() {
  const int64_t first = loose_.front(), last = loose_.back();
  commit_file(path_ + "/" + segment_file(first, last), options_.fsync, [&](const std::string& tmp) {
    h5::File dst = h5::create_file(tmp, true);
    write_root_attrs(dst, first, last - first + 1);
    h5::create_group(dst, "/episodes");
    h5::Handle ocpy(H5Pcreate(H5P_OBJECT_COPY));
    for (int64_t index : loose_) {
      h5::File src = h5::open_file(path_ + "/" + loose_file(index));
      const std::string g = group_path(index);
      if (H5Ocopy(src.id, g.c_str(), dst.id, g.c_str(), ocpy, H5P_DEFAULT) < 0) {
        throw Error(dst.path + ": " + g + ": copy into segment failed (" + h5::error_text() + ")");
      }
    }
    h5::close_file(dst);
  });
  // The segment is committed: the single-episode files are now redundant (a reopen also removes
  // them if this process dies before it does).
  for (int64_t index : loose_) fs::remove(path_ + "/" + loose_file(index));
  loose_.clear();
}

// ---------------------------------------------------------------------------------------------
struct EpisodeReader::Impl {
  std::vector<h5::File> files;
  std::vector<size_t> file_of;  // episode -> index into files
};

namespace {

EpisodeInfo read_info(const h5::File& f, const std::string& g, int64_t index) {
  h5::Handle group = h5::open_group(f, g);
  EpisodeInfo i;
  i.index = index;
  i.task = h5::read_attr_string(f, group, g, "task");
  i.difficulty = h5::read_attr_double(f, group, g, "difficulty");
  i.stage_update = h5::read_attr_int(f, group, g, "stage_update");
  i.stage_frames = h5::read_attr_int(f, group, g, "stage_frames");
  i.episode_return = h5::read_attr_double(f, group, g, "return");
  i.success = h5::read_attr_int(f, group, g, "success") != 0;
  i.length = h5::read_attr_int(f, group, g, "length");
  i.seed = h5::read_attr_int(f, group, g, "seed");
  for (const auto& name : h5::attr_names(f, group, g)) {
    if (kReserved.count(name)) continue;
    switch (h5::attr_kind(group, name)) {
      case h5::AttrKind::kInt: i.extra[name] = h5::read_attr_int(f, group, g, name); break;
      case h5::AttrKind::kFloat: i.extra[name] = h5::read_attr_double(f, group, g, name); break;
      case h5::AttrKind::kString: i.extra[name] = h5::read_attr_string(f, group, g, name); break;
      case h5::AttrKind::kOther:
        fail_input(f.path, g + " attribute " + name, "one integer, number or string", "another type or an array");
    }
  }
  if (i.length <= 0) fail_input(f.path, g, "an episode of length > 0", "length " + std::to_string(i.length));
  const std::string T = std::to_string(i.length);
  auto desc = [&](const std::string& path) {
    h5::Handle d = h5::open_dataset(f, path);
    return h5::describe(f, d, path);
  };
  auto require_rows = [&](const std::string& path, const h5::DatasetDesc& d, const std::string& expected) {
    if (d.dims.empty() || d.dims[0] != i.length || !d.dtype) {
      fail_input(f.path, path, expected, d.type_name + " " + shape_str(d.dims));
    }
  };
  const auto children = h5::children(f, g + "/obs");
  if (children.empty()) fail_input(f.path, g + "/obs", "at least one observation key", "an empty group");
  for (const auto& key : children) {
    const std::string p = g + "/obs/" + key;
    const h5::DatasetDesc d = desc(p);
    require_rows(p, d, "an array [" + T + ",...]");
    i.obs_specs[key] = d.per_step();
  }
  const h5::DatasetDesc a = desc(g + "/actions");
  const bool discrete = a.dtype == torch::kInt64 && a.dims.size() == 1;
  const bool continuous = a.dtype == torch::kFloat32 && a.dims.size() == 2;
  if (!(discrete || continuous) || a.dims[0] != i.length) {
    fail_input(f.path, g + "/actions", "int64 [" + T + "] or float32 [" + T + ",A]", a.type_name + " " + shape_str(a.dims));
  }
  i.action_spec = a.per_step();
  const h5::DatasetDesc r = desc(g + "/rewards");
  if (r.dtype != torch::kFloat32 || r.dims != std::vector<int64_t>{i.length}) {
    fail_input(f.path, g + "/rewards", "float32 [" + T + "]", r.type_name + " " + shape_str(r.dims));
  }
  const h5::DatasetDesc dn = desc(g + "/dones");
  if (dn.dtype != torch::kBool || dn.dims != std::vector<int64_t>{i.length}) {
    fail_input(f.path, g + "/dones", "bool [" + T + "]", dn.type_name + " " + shape_str(dn.dims));
  }
  i.has_terminal_obs = h5::is_group(f.id, g + "/terminal_obs");
  return i;
}

}  // namespace

EpisodeReader::EpisodeReader(const std::string& path) : path_(path), impl_(std::make_unique<Impl>()) {
  h5::init();
  if (!is_episode_store(path)) {
    fail_input(path, "", std::string("an episode store folder (holding the file ") + kMarker + ")",
               fs::exists(path) ? (fs::is_directory(path) ? "a folder without it" : "a file") : "nothing");
  }
  check_marker(path);
  // A concurrent writer may merge single-episode files into a segment and remove them between
  // our listing and our opening them: list again when a listed file has vanished.
  for (int attempt = 0;; ++attempt) {
    const Listing l = scan(path);
    std::vector<std::pair<std::string, std::pair<int64_t, int64_t>>> wanted;
    for (const auto& s : l.segments) wanted.push_back({s.file, {s.first, s.last}});
    for (const auto& [index, file] : l.loose) wanted.push_back({file, {index, index}});
    impl_->files.clear();
    infos_.clear();
    impl_->file_of.clear();
    bool vanished = false;
    for (const auto& [file, range] : wanted) {
      if (!fs::exists(file)) {
        vanished = true;
        break;
      }
      h5::File f = h5::open_file(file);
      h5::Handle root(H5Gopen2(f.id, "/", H5P_DEFAULT));
      const int64_t version = h5::read_attr_int(f, root, "/", "cec_format_version");
      if (version != kEpisodeStoreVersion) {
        fail_input(file, "/ attribute cec_format_version", "format " + std::to_string(kEpisodeStoreVersion),
                   "format " + std::to_string(version));
      }
      const auto names = h5::children(f, "/episodes");
      const int64_t expected = range.second - range.first + 1;
      if (static_cast<int64_t>(names.size()) != expected) {
        fail_input(file, "/episodes", std::to_string(expected) + " episode groups",
                   std::to_string(names.size()));
      }
      for (int64_t index = range.first; index <= range.second; ++index) {
        infos_.push_back(read_info(f, group_path(index), index));
        impl_->file_of.push_back(impl_->files.size());
      }
      impl_->files.push_back(std::move(f));
    }
    if (!vanished) break;
    if (attempt >= 4) throw Error(path + ": store files keep changing under the reader");
  }
}

EpisodeReader::~EpisodeReader() = default;

const EpisodeInfo& EpisodeReader::info(int64_t episode) const {
  check(episode >= 0 && episode < size(), path_ + ": episode " + std::to_string(episode) + " out of range [0, " +
                                              std::to_string(size()) + ")");
  return infos_[static_cast<size_t>(episode)];
}

std::string EpisodeReader::locate(int64_t episode) const {
  info(episode);
  return impl_->files[impl_->file_of[static_cast<size_t>(episode)]].path + ":" + group_path(episode);
}

namespace {

std::pair<int64_t, int64_t> clamp_range(const std::string& where, int64_t length, int64_t begin, int64_t end) {
  if (end < 0) end = length;
  check(begin >= 0 && begin <= end && end <= length,
        where + ": steps [" + std::to_string(begin) + ", " + std::to_string(end) + ") outside [0, " +
            std::to_string(length) + "]");
  return {begin, end};
}

}  // namespace

namespace {
// Rows [begin, end) of one per-step dataset of an episode of `length` steps (range clamped and
// checked), optionally refusing NaN or inf with the file, the dataset and the step.
torch::Tensor read_steps(const h5::File& f, const std::string& p, int64_t length, int64_t begin, int64_t end,
                         bool finite) {
  const auto [b, e] = clamp_range(f.path + ":" + p, length, begin, end);
  torch::Tensor t = h5::read_rows(f, p, b, e);
  if (finite) require_finite(f.path, p, t, b);
  return t;
}
}  // namespace

torch::Tensor EpisodeReader::read_obs(int64_t episode, const std::string& key, int64_t begin, int64_t end) const {
  const EpisodeInfo& i = info(episode);
  const h5::File& f = impl_->files[impl_->file_of[static_cast<size_t>(episode)]];
  const std::string p = group_path(episode) + "/obs/" + key;
  if (!i.obs_specs.count(key)) {
    std::string keys;
    for (const auto& [k, s] : i.obs_specs) keys += (keys.empty() ? "" : ", ") + k;
    fail_input(f.path, p, "an observation key (one of: " + keys + ")", "missing");
  }
  return read_steps(f, p, i.length, begin, end, /*finite=*/true);
}

torch::Tensor EpisodeReader::read_actions(int64_t episode, int64_t begin, int64_t end) const {
  const EpisodeInfo& i = info(episode);
  const h5::File& f = impl_->files[impl_->file_of[static_cast<size_t>(episode)]];
  return read_steps(f, group_path(episode) + "/actions", i.length, begin, end, /*finite=*/true);
}

torch::Tensor EpisodeReader::read_rewards(int64_t episode, int64_t begin, int64_t end) const {
  const EpisodeInfo& i = info(episode);
  const h5::File& f = impl_->files[impl_->file_of[static_cast<size_t>(episode)]];
  return read_steps(f, group_path(episode) + "/rewards", i.length, begin, end, /*finite=*/true);
}

torch::Tensor EpisodeReader::read_dones(int64_t episode, int64_t begin, int64_t end) const {
  const EpisodeInfo& i = info(episode);
  const h5::File& f = impl_->files[impl_->file_of[static_cast<size_t>(episode)]];
  return read_steps(f, group_path(episode) + "/dones", i.length, begin, end, /*finite=*/false);
}

Episode EpisodeReader::read(int64_t episode, const std::vector<std::string>& keys) const {
  Episode ep;
  ep.info = info(episode);
  std::vector<std::string> wanted = keys;
  if (wanted.empty()) {
    for (const auto& [k, s] : ep.info.obs_specs) wanted.push_back(k);
  }
  for (const auto& k : wanted) ep.obs[k] = read_obs(episode, k);
  ep.actions = read_actions(episode);
  ep.rewards = read_rewards(episode);
  ep.dones = read_dones(episode);
  if (ep.info.has_terminal_obs) {
    const h5::File& f = impl_->files[impl_->file_of[static_cast<size_t>(episode)]];
    for (const auto& k : wanted) {
      const std::string p = group_path(episode) + "/terminal_obs/" + k;
      if (h5::is_dataset(f.id, p)) ep.terminal_obs[k] = h5::read_rows(f, p, 0, -1);
    }
  }
  return ep;
}

bool is_episode_store(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) && fs::exists(path + "/" + kMarker, ec);
}

}  // namespace cec::io
