// TensorBoard event files read back through independent paths: the record framing and both
// masked CRCs by hand (a bitwise CRC-32C, not the writer's table) with a hand-written protobuf
// decoder, and, where Debian's python3-protobuf is installed, Python's protobuf with a descriptor
// built in the script from TensorFlow's field numbers.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "cec/core/fs.h"
#include "cec/core/tensorboard.h"
#include "scratch.h"
#include "test_paths.h"
#include "tfevents_reader.h"
#include "skip.h"

namespace {

namespace fs = std::filesystem;
using cec::core::TensorboardWriter;

struct Written {
  int64_t step;
  std::string tag;
  double value;
};

// Edge cases: 0 (omitted by proto3 outside a oneof), negatives, a step past 2^32, float rounding.
const std::vector<Written> kScalars = {
    {0, "train/loss", 1.3862944},      {0, "train/lr", 1e-5},         {10, "train/loss", 0.0},
    {10, "train/grad_norm", -2.5},     {5000000000LL, "ppo/frames_per_s", 12345.678},
    {7, "eval/success_level_2", 0.1}, {7, "a tag with spaces/and_more", 3.0e38},
};

std::string write_sample(const std::string& dir) {
  TensorboardWriter w(dir);
  for (const auto& s : kScalars) w.scalar(s.tag, s.step, s.value, 1700000000.25);
  w.scalars(11, {{"train/loss", 0.5}, {"train/lr", 2e-4}}, 1700000001.5);
  w.restart(12, 1700000002.0);
  w.flush();
  return w.path();
}

// A python3 that can import google.protobuf (Debian's lives in /usr/bin/python3, which a pyenv
// python3 on PATH hides); "" when none can.
std::string python_with_protobuf() {
  for (const char* candidate : {"/usr/bin/python3", "python3"})
    if (std::system((std::string(candidate) + " -c 'import google.protobuf' > /dev/null 2>&1").c_str()) == 0)
      return candidate;
  return "";
}


}  // namespace

TEST_CASE("tensorboard: CRC-32C of the standard test vector, and the table against a bitwise CRC", "[tensorboard]") {
  const std::string v = "123456789";
  CHECK(cec::core::crc32c(v.data(), v.size()) == 0xE3069283u);
  CHECK(cec::test::bitwise_crc32c(v) == 0xE3069283u);
  CHECK(cec::core::crc32c("", 0) == 0u);
  std::string bytes;
  for (int i = 0; i < 1000; ++i) {
    bytes.push_back(static_cast<char>((i * 131 + 7) & 0xff));
    CHECK(cec::core::crc32c(bytes.data(), bytes.size()) == cec::test::bitwise_crc32c(bytes));
    CHECK(cec::core::masked_crc32c(bytes.data(), bytes.size()) == cec::test::bitwise_masked_crc32c(bytes));
  }
}

TEST_CASE("tensorboard: an events file read back by hand: framing, CRCs, Event and Summary fields", "[tensorboard]") {
  const std::string dir = cec::test::fresh_dir("test_tmp/core", "tensorboard_by_hand");
  const double before = TensorboardWriter::now();
  const std::string path = write_sample(dir);
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string name = fs::path(path).filename().string();
  INFO(name);
  REQUIRE(name.rfind("events.out.tfevents.", 0) == 0);
  const long long secs = std::stoll(name.substr(20));
  CHECK(std::abs(static_cast<double>(secs) - before) <= 2.0);
  CHECK(name == "events.out.tfevents." + std::to_string(secs) + "." + host);

  const auto events = cec::test::read_tfevents(path);
  REQUIRE(events.size() == 1 + kScalars.size() + 2);
  CHECK(events[0].file_version == "brain.Event:2");
  CHECK(events[0].step == 0);
  CHECK(std::abs(events[0].wall_time - before) <= 2.0);
  CHECK_FALSE(events[0].has_summary);
  for (size_t i = 0; i < kScalars.size(); ++i) {
    const auto& e = events[1 + i];
    INFO("scalar " << i);
    CHECK(e.has_summary);
    CHECK(e.step == kScalars[i].step);
    CHECK(e.wall_time == 1700000000.25);
    REQUIRE(e.values.size() == 1);
    CHECK(e.values[0].first == kScalars[i].tag);
    CHECK(e.values[0].second == static_cast<float>(kScalars[i].value));
  }
  const auto& both = events[1 + kScalars.size()];
  CHECK(both.step == 11);
  REQUIRE(both.values.size() == 2);
  CHECK(both.values[0] == std::pair<std::string, float>{"train/loss", 0.5f});
  CHECK(both.values[1] == std::pair<std::string, float>{"train/lr", 2e-4f});
  const auto& restart = events.back();
  CHECK(restart.step == 12);
  CHECK(restart.session_status == 1);  // SessionLog.START
  CHECK_FALSE(restart.has_summary);

  // The scalars of one tag across the files of a folder, in order.
  const auto loss = cec::test::tfevents_scalars({path}, "train/loss");
  REQUIRE(loss.size() == 3);
  CHECK(loss[1] == std::pair<int64_t, float>{10, 0.0f});
}

TEST_CASE("tensorboard: a second writer in the same folder and second gets its own file", "[tensorboard]") {
  const std::string dir = cec::test::fresh_dir("test_tmp/core", "tensorboard_two_files");
  TensorboardWriter a(dir), b(dir);
  a.scalar("x", 1, 1.0);
  b.scalar("x", 2, 2.0);
  CHECK(a.path() != b.path());
  const auto files = cec::test::tfevents_files(dir);
  REQUIRE(files.size() == 2);
  const auto xs = cec::test::tfevents_scalars(files, "x");
  REQUIRE(xs.size() == 2);
  CHECK(xs[0].second + xs[1].second == 3.0f);
}

TEST_CASE("tensorboard: an unwritable folder fails naming the path", "[tensorboard]") {
  const std::string dir = cec::test::fresh_dir("test_tmp/core", "tensorboard_unwritable");
  cec::core::atomic_write_text(dir + "/file", "x");
  CHECK_THROWS_WITH(TensorboardWriter(dir + "/file/sub"), Catch::Contains(dir + "/file"));
}

TEST_CASE("tensorboard: Python's protobuf decodes the file to the same scalars", "[tensorboard]") {
  const std::string python = python_with_protobuf();
  if (python.empty()) {
    CEC_SKIP("setup", "no python3 with google.protobuf (Debian: apt-get install python3-protobuf)");
  }
  const std::string dir = cec::test::fresh_dir("test_tmp/core", "tensorboard_python");
  const std::string path = write_sample(dir);
  // scripts/tfevents_dump.py: the record framing by struct, each Event by a message class built from
  // TensorFlow's field numbers.
  const std::string cmd = python + " " + CEC_SOURCE_DIR + "/scripts/tfevents_dump.py " + path + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  INFO(out);
  REQUIRE(::pclose(p) == 0);

  std::istringstream in(out);
  std::string kind;
  std::vector<Written> scalars;
  std::vector<std::pair<int64_t, int>> sessions;
  std::string version;
  while (in >> kind) {
    if (kind == "file_version") {
      in >> version;
    } else if (kind == "scalar") {
      long long step;
      std::string wall, tag, value;
      in >> step >> wall >> tag >> value;
      for (size_t at; (at = tag.find("%20")) != std::string::npos;) tag.replace(at, 3, " ");
      scalars.push_back({step, tag, std::stod(value)});
    } else if (kind == "session") {
      long long step;
      int status;
      in >> step >> status;
      sessions.emplace_back(step, status);
    } else {
      FAIL("unexpected line kind " << kind);
    }
  }
  CHECK(version == "brain.Event:2");
  REQUIRE(scalars.size() == kScalars.size() + 2);
  for (size_t i = 0; i < kScalars.size(); ++i) {
    INFO("scalar " << i);
    CHECK(scalars[i].step == kScalars[i].step);
    CHECK(scalars[i].tag == kScalars[i].tag);
    CHECK(static_cast<float>(scalars[i].value) == static_cast<float>(kScalars[i].value));
  }
  CHECK(scalars[kScalars.size()].step == 11);
  CHECK(scalars[kScalars.size() + 1].tag == "train/lr");
  REQUIRE(sessions.size() == 1);
  CHECK(sessions[0] == std::pair<int64_t, int>{12, 1});
}
