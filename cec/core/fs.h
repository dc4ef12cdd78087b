// File-system helpers with the durability rules of the project: whatever was written survives a
// kill, and a file is either the old version or the new one, never half of each.
#pragma once
#include <functional>
#include <string>

namespace cec::core {

// Writes through `write` into PATH.tmp, fsyncs it, renames it over PATH and fsyncs the folder.
void atomic_write(const std::string& path, const std::function<void(const std::string& tmp_path)>& write);
void atomic_write_text(const std::string& path, const std::string& text);
void fsync_path(const std::string& path);
void ensure_dir(const std::string& path);
bool file_exists(const std::string& path);
std::string read_text(const std::string& path);

}  // namespace cec::core
