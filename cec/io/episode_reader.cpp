// The reader: lists and opens a store's committed files once (listing again when a concurrent
// writer merges files away meanwhile), checks every episode's metadata, reads step ranges lazily.
#include "cec/io/episode_reader.h"

#include <filesystem>

#include "cec/core/error.h"
#include "cec/io/h5.h"
#include "cec/io/store_layout.h"

namespace fs = std::filesystem;

namespace cec::io {

using store::group_path;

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
    if (is_standard_attr(name)) continue;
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
      fail_input(f.path, path, expected, d.type_name + " " + core::shape_str(d.dims));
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
    fail_input(f.path, g + "/actions", "int64 [" + T + "] or float32 [" + T + ",A]", a.type_name + " " + core::shape_str(a.dims));
  }
  i.action_spec = a.per_step();
  const h5::DatasetDesc r = desc(g + "/rewards");
  if (r.dtype != torch::kFloat32 || r.dims != std::vector<int64_t>{i.length}) {
    fail_input(f.path, g + "/rewards", "float32 [" + T + "]", r.type_name + " " + core::shape_str(r.dims));
  }
  const h5::DatasetDesc dn = desc(g + "/dones");
  if (dn.dtype != torch::kBool || dn.dims != std::vector<int64_t>{i.length}) {
    fail_input(f.path, g + "/dones", "bool [" + T + "]", dn.type_name + " " + core::shape_str(dn.dims));
  }
  i.has_terminal_obs = h5::is_group(f.id, g + "/terminal_obs");
  return i;
}

std::pair<int64_t, int64_t> clamp_range(const std::string& where, int64_t length, int64_t begin, int64_t end) {
  if (end < 0) end = length;
  check(begin >= 0 && begin <= end && end <= length,
        where + ": steps [" + std::to_string(begin) + ", " + std::to_string(end) + ") outside [0, " +
            std::to_string(length) + "]");
  return {begin, end};
}

// Rows [begin, end) of one per-step dataset of an episode of `length` steps (range clamped and
// checked), optionally refusing NaN or inf with the file, the dataset and the step.
torch::Tensor read_steps(const h5::File& f, const std::string& p, int64_t length, int64_t begin, int64_t end,
                         bool finite) {
  const auto [b, e] = clamp_range(f.path + ":" + p, length, begin, end);
  torch::Tensor t = h5::read_rows(f, p, b, e);
  if (finite) require_finite_steps(f.path, p, t, b);
  return t;
}
}  // namespace

EpisodeReader::EpisodeReader(const std::string& path) : path_(path), impl_(std::make_unique<Impl>()) {
  h5::init();
  h5::require_threadsafe(path);
  if (!is_episode_store(path)) {
    fail_input(path, "", std::string("an episode store folder (holding the file ") + store::kMarker + ")",
               fs::exists(path) ? (fs::is_directory(path) ? "a folder without it" : "a file") : "nothing");
  }
  store::check_marker(path);
  // A concurrent writer may merge single-episode files into a segment and remove them between
  // our listing and our opening them: list again when a listed file has vanished.
  for (int attempt = 0;; ++attempt) {
    const store::Listing l = store::scan(path);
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

}  // namespace cec::io
