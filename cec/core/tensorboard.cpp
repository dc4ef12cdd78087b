// TensorBoard event files.
#include "cec/core/tensorboard.h"

#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/tensorboard_event.pb.h"

namespace cec::core {

namespace {

constexpr std::array<uint32_t, 256> crc32c_table() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = crc32c_table();

void put_le(std::string& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "localhost";
  std::string h(buf);
  for (char& c : h)
    if (c == '/') c = '_';
  return h;
}

}  // namespace

uint32_t crc32c(const void* data, size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ p[i]) & 0xff] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

uint32_t masked_crc32c(const void* data, size_t size) {
  const uint32_t c = crc32c(data, size);
  return ((c >> 15) | (c << 17)) + 0xa282ead8u;
}

double TensorboardWriter::now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

TensorboardWriter::TensorboardWriter(const std::string& dir) {
  ensure_dir(dir);
  const double t = now();
  const std::string name = "events.out.tfevents." + std::to_string(static_cast<long long>(t)) + "." + host_name();
  const std::string base = (std::filesystem::path(dir) / name).string();
  // "x": never append to (or truncate) another writer's file.
  for (int n = 0; !file_; ++n) {
    path_ = n == 0 ? base : base + "." + std::to_string(n);
    file_ = std::fopen(path_.c_str(), "wbx");
    if (!file_ && (errno != EEXIST || n >= 1000)) throw Error(path_ + ": cannot create: " + std::strerror(errno));
  }
  tensorflow::Event e;
  e.set_wall_time(t);
  e.set_file_version("brain.Event:2");
  write_event(e.SerializeAsString());
}

TensorboardWriter::~TensorboardWriter() {
  if (file_) std::fclose(file_);
}

void TensorboardWriter::write_event(const std::string& event) {
  std::string record;
  record.reserve(event.size() + 16);
  put_le(record, event.size(), 8);
  put_le(record, masked_crc32c(record.data(), 8), 4);
  record += event;
  put_le(record, masked_crc32c(event.data(), event.size()), 4);
  // One fwrite of the whole record, then flushed: a kill leaves whole records (at worst a torn
  // last one, which readers take for the end of the file).
  if (std::fwrite(record.data(), 1, record.size(), file_) != record.size() || std::fflush(file_) != 0)
    throw Error(path_ + ": write failed: " + std::strerror(errno));
}

void TensorboardWriter::scalar(const std::string& tag, int64_t step, double value, double wall_time) {
  scalars(step, {{tag, value}}, wall_time);
}

void TensorboardWriter::scalars(int64_t step, const std::vector<std::pair<std::string, double>>& values,
                                double wall_time) {
  tensorflow::Event e;
  e.set_wall_time(wall_time);
  e.set_step(step);
  auto* summary = e.mutable_summary();
  for (const auto& [tag, value] : values) {
    auto* v = summary->add_value();
    v->set_tag(tag);
    v->set_simple_value(static_cast<float>(value));
  }
  write_event(e.SerializeAsString());
}

void TensorboardWriter::restart(int64_t step, double wall_time) {
  tensorflow::Event e;
  e.set_wall_time(wall_time);
  e.set_step(step);
  e.mutable_session_log()->set_status(tensorflow::SessionLog::START);
  write_event(e.SerializeAsString());
}

void TensorboardWriter::flush() {
  if (file_ && std::fflush(file_) != 0) throw Error(path_ + ": flush failed: " + std::strerror(errno));
}

}  // namespace cec::core
