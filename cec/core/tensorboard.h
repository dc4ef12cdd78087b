// TensorBoard event files (`tensorboard --logdir runs/`): scalars as tensorflow.Event records in
// events.out.tfevents.<unix seconds>.<hostname>, TensorFlow's record framing (length, masked
// CRC-32C of the length, the serialised Event, masked CRC-32C of it). Each record is written whole
// and flushed, so a killed process leaves every scalar it logged readable.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace cec::core {

// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), and TensorFlow's masked form of it
// ((crc >> 15 | crc << 17) + 0xa282ead8) that the record framing stores.
uint32_t crc32c(const void* data, size_t size);
uint32_t masked_crc32c(const void* data, size_t size);

class TensorboardWriter {
 public:
  // Creates `dir` and a new events file in it (".1", ".2", ... appended when the name is taken:
  // a resume within the same second), starting with the file_version event "brain.Event:2".
  explicit TensorboardWriter(const std::string& dir);
  ~TensorboardWriter();
  TensorboardWriter(const TensorboardWriter&) = delete;
  TensorboardWriter& operator=(const TensorboardWriter&) = delete;

  // One Summary with one simple_value (a float: TensorBoard's scalar type).
  void scalar(const std::string& tag, int64_t step, double value, double wall_time = now());
  // Several scalars of one step in one Event.
  void scalars(int64_t step, const std::vector<std::pair<std::string, double>>& values, double wall_time = now());
  // A restart at `step` (SessionLog START), written first by a resumed run: TensorBoard drops the
  // scalars of the run's earlier files at steps >= step, which the killed run logged after its
  // last checkpoint and the resumed run logs again.
  void restart(int64_t step, double wall_time = now());
  void flush();
  const std::string& path() const { return path_; }

  // Seconds since the Unix epoch.
  static double now();

 private:
  void write_event(const std::string& event);

  std::string path_;
  std::FILE* file_ = nullptr;
};

}  // namespace cec::core
