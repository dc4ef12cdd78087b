// File-system helpers with the durability rules of the project: whatever was written survives a
// kill, and a file is either the old version or the new one, never half of each.
#pragma once
#include <torch/serialize/output-archive.h>

#include <functional>
#include <string>

namespace cec::core {

// Writes through `write` into PATH.tmp, fsyncs it, renames it over PATH and fsyncs the folder. When
// `write` or the fsync fails, PATH.tmp is removed and the error propagates (PATH is untouched).
void atomic_write(const std::string& path, const std::function<void(const std::string& tmp_path)>& write);
// Text or binary bytes; a short write (disk full, `ulimit -f`) is a cec::Error naming the file and
// the system's reason.
void atomic_write_text(const std::string& path, const std::string& text);
// LibTorch archives and TorchScript modules are serialised to memory first and written by
// atomic_write_text: LibTorch's own file writer aborts the process (an exception from a
// destructor) when the disk fills up.
void atomic_write_archive(const std::string& path, torch::serialize::OutputArchive& archive);
void fsync_path(const std::string& path);
void ensure_dir(const std::string& path);
bool file_exists(const std::string& path);
std::string read_text(const std::string& path);

}  // namespace cec::core
