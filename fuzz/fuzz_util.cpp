#include "fuzz_util.h"

#include <hdf5.h>
#include <spdlog/spdlog.h>
#include <torch/torch.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <typeinfo>

#include "cec/core/error.h"

namespace fs = std::filesystem;

namespace cec::fuzz {

void init() {
  spdlog::set_level(spdlog::level::off);
  torch::set_num_threads(1);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

std::string fresh_dir() {
  static const std::string dir = [] {
    const std::string base = fs::is_directory("/dev/shm") ? "/dev/shm" : fs::temp_directory_path().string();
    return base + "/cec-fuzz-" + std::to_string(::getpid());
  }();
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  return dir;
}

void write_file(const std::string& path, const uint8_t* data, size_t size) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!f) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}

void write_file(const std::string& path, const std::string& text) {
  write_file(path, reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

std::string expect_clear_error(const std::string& names, const std::function<void()>& read) {
  try {
    read();
  } catch (const cec::InputError&) {
    // The intended outcome for a corrupt input.
  } catch (const cec::Error& e) {
    if (std::string(e.what()).find(names) == std::string::npos)
      return std::string("a cec::Error not naming ") + names + ": " + e.what();
  } catch (const c10::Error& e) {
    return std::string("c10::Error: ") + e.what_without_backtrace();
  } catch (const std::exception& e) {
    return std::string(typeid(e).name()) + ": " + e.what();
  } catch (...) {
    return "an exception of unknown type";
  }
  return "";
}

std::string source_dir() { return CEC_FUZZ_SOURCE_DIR; }

}  // namespace cec::fuzz
