// RoboMimic HDF5 files (robomimic's published dataset layout): a reader for files made by
// robomimic's tools or by h5py, and a writer whose files load in robomimic's own dataset class.
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cec/core/torch_dtype.h"

namespace cec::io {

// One demonstration as held in memory. N = number of samples.
struct RoboMimicDemo {
  std::map<std::string, torch::Tensor> obs;       // key -> [N, ...]: low-dim float64, images [N,H,W,3] uint8
  std::map<std::string, torch::Tensor> next_obs;  // same keys and shapes as obs (may be empty)
  torch::Tensor actions;                          // [N, A] float64 in [-1, 1] (A = 7 for one arm)
  torch::Tensor rewards;                          // [N] float64
  torch::Tensor dones;                            // [N] int64 (0/1)
  torch::Tensor states;                           // [N, D] float64 simulator states (may be undefined)
  std::string model_file;                         // MJCF XML; empty = attribute not written
};

// Metadata of one demo, read at open without loading data.
struct RoboMimicDemoInfo {
  std::string name;         // "demo_12"
  int64_t number = 0;       // 12
  int64_t num_samples = 0;  // attr num_samples
  bool has_model_file = false;
};

struct RoboMimicReadOptions {
  bool image_chw = false;     // images [N,H,W,C] uint8 -> [N,C,H,W]
  bool lowdim_float32 = false;  // low-dim float64 -> float32
  bool next_obs = false;      // also read next_obs/<key>
};

class RoboMimicReader {
 public:
  explicit RoboMimicReader(const std::string& path);
  ~RoboMimicReader();
  RoboMimicReader(const RoboMimicReader&) = delete;
  RoboMimicReader& operator=(const RoboMimicReader&) = delete;

  const std::string& path() const { return path_; }
  int64_t total() const { return total_; }                     // data attr `total`
  const std::string& env_args() const { return env_args_; }    // data attr `env_args` (JSON text)
  // Demos sorted by N as an integer (demo_2 before demo_10).
  const std::vector<RoboMimicDemoInfo>& demos() const { return demos_; }
  const RoboMimicDemoInfo& demo(const std::string& name) const;
  // Per-step types of obs/<key> (of the first demo; every read checks its own demo).
  const std::map<std::string, core::ArraySpec>& obs_specs() const { return obs_specs_; }
  int64_t action_dim() const { return action_dim_; }

  std::vector<std::string> filter_keys() const;  // names under mask/
  // Demo names listed by mask/<key>, in integer order; an error when missing, empty, or naming
  // a demo that does not exist.
  std::vector<std::string> filter(const std::string& key) const;

  // Steps [begin, end) of obs/<key> (or next_obs/<key>) of one demo, validated (finite low-dim).
  torch::Tensor read_obs(const std::string& demo, const std::string& key, int64_t begin = 0,
                         int64_t end = -1, const RoboMimicReadOptions& options = {}) const;
  // actions [N, A] float64, checked finite and within [-1, 1].
  torch::Tensor read_actions(const std::string& demo) const;
  // rewards [N] float64 (checked finite) and dones [N] int64, as stored.
  torch::Tensor read_rewards(const std::string& demo) const;
  torch::Tensor read_dones(const std::string& demo) const;
  // The demo with the chosen obs keys (all when empty); states read when present.
  RoboMimicDemo read_demo(const std::string& demo, const std::vector<std::string>& keys = {},
                          const RoboMimicReadOptions& options = {}) const;
  std::string model_file(const std::string& demo) const;

  struct Impl;

 private:
  std::string path_, env_args_;
  int64_t total_ = 0, action_dim_ = 0;
  std::vector<RoboMimicDemoInfo> demos_;
  std::map<std::string, core::ArraySpec> obs_specs_;
  std::unique_ptr<Impl> impl_;
};

struct RoboMimicWriterOptions {
  int64_t first_demo = 0;    // number of the first demo (demo_0, demo_1, ...)
  int deflate_level = 4;     // compression of image datasets (low-dim stays uncompressed)
};

// Writes PATH.tmp and renames it to PATH on close(): the file appears whole or not at all.
class RoboMimicWriter {
 public:
  // env_args_json: {"env_name": ..., "env_version": ..., "type": 1, "env_kwargs": {...}}
  RoboMimicWriter(const std::string& path, const std::string& env_args_json,
                  RoboMimicWriterOptions options = {});
  ~RoboMimicWriter();  // abandons (removes) PATH.tmp when close() was not called
  RoboMimicWriter(const RoboMimicWriter&) = delete;
  RoboMimicWriter& operator=(const RoboMimicWriter&) = delete;

  // Validates (shapes, finite, actions in [-1, 1], N > 0) and writes data/demo_N; returns its name.
  std::string add_demo(const RoboMimicDemo& demo);
  // Writes mask/<key> as fixed-length byte strings; demos must exist and the list be non-empty.
  void add_filter_key(const std::string& key, const std::vector<std::string>& demos);
  int64_t num_demos() const;
  // Writes data attr `total`, closes and commits the file.
  void close();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// True when the HDF5 file at `path` has the RoboMimic layout (a `data` group with demo_* groups
// or a `total` attribute). False for folders and non-HDF5 files.
bool is_robomimic_file(const std::string& path);

}  // namespace cec::io
