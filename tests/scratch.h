// Scratch files of the tests, under the build folder: one definition of "a fresh folder" and "a
// path that does not exist yet" for every test binary.
#pragma once
#include <filesystem>
#include <string>

#include "test_paths.h"

namespace cec::test {

// CEC_BINARY_DIR/area/name as an empty folder (removed first if it was there).
inline std::string fresh_dir(const std::string& area, const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(CEC_BINARY_DIR) / area / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

// CEC_BINARY_DIR/area/name removed, its parent folder created: where a test writes one file or
// lets the code under test create the folder.
inline std::string fresh_path(const std::string& area, const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(CEC_BINARY_DIR) / area / name;
  std::filesystem::create_directories(p.parent_path());
  std::filesystem::remove_all(p);
  return p.string();
}

}  // namespace cec::test
