// The writer's commits: one file per episode written to PATH.tmp and renamed into place (fsynced
// when durable), merged into segment files by HDF5 object copies; the store's flock for one writer.
#include "cec/io/episode_writer.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/io/h5.h"
#include "cec/io/store_layout.h"

namespace fs = std::filesystem;

namespace cec::io {

using store::group_path;
using store::loose_file;
using store::segment_file;

namespace {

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

EpisodeWriter::EpisodeWriter(const std::string& path, EpisodeWriterOptions options)
    : path_(path), options_(options) {
  h5::init();
  check(options_.segment_episodes >= 1, "EpisodeWriterOptions::segment_episodes must be >= 1");
  check(options_.deflate_level >= 0 && options_.deflate_level <= 9, "EpisodeWriterOptions::deflate_level must be in 0..9");
  if (fs::exists(path) && !fs::is_directory(path)) {
    fail_input(path, "", "an episode store folder (or a new path)", "an existing file");
  }
  core::ensure_dir(path);
  const std::string marker = path + "/" + store::kMarker;
  if (!fs::exists(marker)) {
    if (!fs::is_empty(path)) fail_input(path, "", "an empty folder or an episode store", "a folder with other files");
    core::atomic_write_text(marker, store::marker_text() + "\n");
  }
  store::check_marker(path);
  // One writer per store; the lock dies with its process, so a killed writer never blocks resume.
  lock_fd_ = ::open((path + "/" + store::kLock).c_str(), O_RDWR | O_CREAT, 0644);
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string why = std::strerror(errno);
    if (lock_fd_ >= 0) ::close(lock_fd_);
    lock_fd_ = -1;
    throw Error(path + ": another writer holds the store (" + why + ")");
  }
  const store::Listing l = store::scan(path);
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
  const Episode ep = validated_episode(path_, index, episode);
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

}  // namespace cec::io
