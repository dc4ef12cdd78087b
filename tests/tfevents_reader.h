// An independent reader of TensorBoard event files for the tests: the record framing parsed by
// hand, both masked CRCs checked with a bitwise CRC-32C (not the writer's table), and the Event
// protobuf decoded by a minimal varint / wire-type reader (not protobuf's library).
#pragma once
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cec/core/fs.h"

namespace cec::test {

// Bit by bit, straight from the reflected Castagnoli polynomial.
inline uint32_t bitwise_crc32c(const std::string& bytes) {
  uint32_t crc = 0xffffffffu;
  for (const unsigned char b : bytes) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0x82F63B78u & (0u - (crc & 1u)));
  }
  return ~crc;
}
inline uint32_t bitwise_masked_crc32c(const std::string& bytes) {
  const uint32_t c = bitwise_crc32c(bytes);
  return ((c >> 15) | (c << 17)) + 0xa282ead8u;
}

struct TfEvent {
  double wall_time = 0;
  int64_t step = 0;
  std::string file_version;
  bool has_summary = false;
  std::vector<std::pair<std::string, float>> values;  // Summary.Value (tag, simple_value)
  int session_status = -1;                            // SessionLog.status; -1 = no session_log
};

namespace tfevents_detail {
inline uint64_t little_endian(const std::string& s, size_t at, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}

// Protobuf wire format: (field << 3 | wire type) keys, varints, 64/32-bit fixed, length-delimited.
struct Wire {
  const std::string& s;
  size_t pos, end;
  bool done() const { return pos >= end; }
  uint64_t varint() {
    uint64_t v = 0;
    for (int shift = 0;; shift += 7) {
      REQUIRE(pos < end);
      REQUIRE(shift < 64);
      const auto b = static_cast<unsigned char>(s[pos++]);
      v |= static_cast<uint64_t>(b & 0x7f) << shift;
      if (!(b & 0x80)) return v;
    }
  }
  uint64_t fixed(int bytes) {
    REQUIRE(pos + bytes <= end);
    const uint64_t v = little_endian(s, pos, bytes);
    pos += bytes;
    return v;
  }
  std::pair<size_t, size_t> bytes() {
    const uint64_t n = varint();
    REQUIRE(pos + n <= end);
    const std::pair<size_t, size_t> r{pos, pos + n};
    pos += n;
    return r;
  }
  void skip(int wire_type) {
    if (wire_type == 0) varint();
    else if (wire_type == 1) fixed(8);
    else if (wire_type == 2) bytes();
    else if (wire_type == 5) fixed(4);
    else FAIL("unexpected wire type " << wire_type);
  }
};

inline double as_double(uint64_t bits) {
  double d;
  std::memcpy(&d, &bits, 8);
  return d;
}
inline float as_float(uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

// Summary.Value: tag = 1 (string), simple_value = 2 (float).
inline std::pair<std::string, float> decode_value(const std::string& s, size_t begin, size_t end) {
  Wire w{s, begin, end};
  std::pair<std::string, float> v{"", 0.0f};
  while (!w.done()) {
    const uint64_t key = w.varint();
    const int field = static_cast<int>(key >> 3), type = static_cast<int>(key & 7);
    if (field == 1 && type == 2) {
      const auto [a, b] = w.bytes();
      v.first = s.substr(a, b - a);
    } else if (field == 2 && type == 5) {
      v.second = as_float(static_cast<uint32_t>(w.fixed(4)));
    } else {
      w.skip(type);
    }
  }
  return v;
}

// Event: wall_time = 1 (double), step = 2 (int64), file_version = 3 (string), summary = 5,
// session_log = 7 (SessionLog: status = 1).
inline TfEvent decode_event(const std::string& s) {
  Wire w{s, 0, s.size()};
  TfEvent e;
  while (!w.done()) {
    const uint64_t key = w.varint();
    const int field = static_cast<int>(key >> 3), type = static_cast<int>(key & 7);
    if (field == 1 && type == 1) {
      e.wall_time = as_double(w.fixed(8));
    } else if (field == 2 && type == 0) {
      e.step = static_cast<int64_t>(w.varint());
    } else if (field == 3 && type == 2) {
      const auto [a, b] = w.bytes();
      e.file_version = s.substr(a, b - a);
    } else if (field == 5 && type == 2) {
      e.has_summary = true;
      const auto [a, b] = w.bytes();
      Wire sw{s, a, b};
      while (!sw.done()) {
        const uint64_t k = sw.varint();
        if ((k >> 3) == 1 && (k & 7) == 2) {
          const auto [va, vb] = sw.bytes();
          e.values.push_back(decode_value(s, va, vb));
        } else {
          sw.skip(static_cast<int>(k & 7));
        }
      }
    } else if (field == 7 && type == 2) {
      const auto [a, b] = w.bytes();
      Wire lw{s, a, b};
      e.session_status = 0;
      while (!lw.done()) {
        const uint64_t k = lw.varint();
        if ((k >> 3) == 1 && (k & 7) == 0) e.session_status = static_cast<int>(lw.varint());
        else lw.skip(static_cast<int>(k & 7));
      }
    } else {
      w.skip(type);
    }
  }
  return e;
}
}  // namespace tfevents_detail

// Every record of an events file, each CRC checked; a torn or corrupt record fails the test.
inline std::vector<TfEvent> read_tfevents(const std::string& path) {
  using namespace tfevents_detail;
  const std::string f = cec::core::read_text(path);
  std::vector<TfEvent> out;
  size_t pos = 0;
  while (pos < f.size()) {
    INFO(path << ": record " << out.size() << " at byte " << pos);
    REQUIRE(pos + 12 <= f.size());
    const std::string len_bytes = f.substr(pos, 8);
    const uint64_t len = little_endian(f, pos, 8);
    REQUIRE(little_endian(f, pos + 8, 4) == bitwise_masked_crc32c(len_bytes));
    REQUIRE(pos + 12 + len + 4 <= f.size());
    const std::string data = f.substr(pos + 12, len);
    REQUIRE(little_endian(f, pos + 12 + len, 4) == bitwise_masked_crc32c(data));
    out.push_back(decode_event(data));
    pos += 12 + len + 4;
  }
  return out;
}

// The events files of a folder (not its subfolders), sorted by name as TensorBoard reads them.
inline std::vector<std::string> tfevents_files(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().filename().string().rfind("events.out.tfevents.", 0) == 0)
      out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// (step, value) of every scalar `tag` in the events of the files, in file order.
inline std::vector<std::pair<int64_t, float>> tfevents_scalars(const std::vector<std::string>& files,
                                                                const std::string& tag) {
  std::vector<std::pair<int64_t, float>> out;
  for (const auto& file : files)
    for (const auto& e : read_tfevents(file))
      for (const auto& [t, v] : e.values)
        if (t == tag) out.emplace_back(e.step, v);
  return out;
}

// What TensorBoard shows of `tag` for a run folder's files: (step, value) in file order, where a
// restart (SessionLog START at step s) drops the values read before it at steps >= s, as
// TensorBoard's event accumulator purges a restarted run's orphaned scalars.
inline std::vector<std::pair<int64_t, float>> tfevents_view(const std::vector<std::string>& files,
                                                             const std::string& tag) {
  std::vector<std::pair<int64_t, float>> out;
  for (const auto& file : files)
    for (const auto& e : read_tfevents(file)) {
      if (e.session_status == 1)
        out.erase(std::remove_if(out.begin(), out.end(), [&](const auto& p) { return p.first >= e.step; }), out.end());
      for (const auto& [t, v] : e.values)
        if (t == tag) out.emplace_back(e.step, v);
    }
  return out;
}

}  // namespace cec::test
