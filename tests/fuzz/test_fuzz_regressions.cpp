// The inputs the fuzzers found (scripts/fuzz.sh), replayed through the same readers
// (fuzz/readers.h) in the normal build: each must now be read or refused with a clear input error.
// tests/fuzz/findings/<reader>/<name> (a finding is copied there when it is fixed).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "readers.h"
#include "test_paths.h"

namespace fs = std::filesystem;

namespace {

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string feed_text(const std::string& reader, const std::string& bytes) {
  return cec::fuzz::feed(reader, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

}  // namespace

TEST_CASE("fuzz findings: every kept input is read or refused with a clear input error", "[fuzz]") {
  const fs::path root = fs::path(CEC_SOURCE_DIR) / "tests/fuzz/findings";
  int inputs = 0;
  for (const std::string& reader : cec::fuzz::reader_names()) {
    if (!fs::is_directory(root / reader)) continue;
    for (const auto& entry : fs::directory_iterator(root / reader)) {
      INFO(reader << ": " << entry.path().filename().string());
      CHECK(feed_text(reader, bytes_of(entry.path())).empty());
      ++inputs;
    }
  }
  CHECK(inputs > 0);
}

TEST_CASE("fuzz readers: hand-made inputs of each kind", "[fuzz]") {
  // A config whose top is a scalar or a list (found by fuzz_config: yaml-cpp's BadSubscript
  // escaped `cec train`).
  CHECK(feed_text("config", std::string(1, '\0') + "just a scalar\n").empty());
  CHECK(feed_text("config", std::string(1, '\1') + "- a\n- list\n").empty());
  // Files that are not what the reader expects at all.
  for (const std::string& reader : cec::fuzz::reader_names()) {
    INFO(reader);
    CHECK(feed_text(reader, "").empty());
    CHECK(feed_text(reader, std::string("\x89HDF\r\n\x1a\n", 8) + std::string(100, '\0')).empty());
    CHECK(feed_text(reader, "PK\x03\x04 not a zip").empty());
  }
  CHECK(feed_text("no_such_reader", "") == "no reader named 'no_such_reader'");
}
