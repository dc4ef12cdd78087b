// Small dataset files for the curricula and data tests: episode stores and RoboMimic files whose
// every step carries its identity (episode tag, step), and raw-HDF5 helpers that damage files the
// way other tools could (a NaN written in place, an empty filter key).
#pragma once
#include <hdf5.h>
#include <stdlib.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cec/io/episode_store.h"
#include "cec/io/robomimic.h"

namespace cec::testing {

// A fresh folder under /tmp, removed with its contents at scope exit.
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/cec_loader_test_XXXXXX";
    path = mkdtemp(tmpl);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string operator/(const std::string& name) const { return path + "/" + name; }
};

// Episode `tag` with T steps. obs "pos" float32 [T,2] = (tag, t); obs "rgb" uint8 [T,3,4,5] filled
// with (tag * 16 + t) % 200; actions discrete tag * 1000 + t, or continuous float32 [T,2] =
// (tag, t) / 1000. The terminal observation (pos = (-1, -1), rgb = 255) must never reach a batch.
inline io::Episode tagged_episode(int64_t tag, int64_t T, const std::string& task, double difficulty, int64_t stage,
                                  bool success = true, bool discrete = true) {
  io::Episode e;
  e.info.task = task;
  e.info.difficulty = difficulty;
  e.info.stage_update = stage;
  e.info.stage_frames = stage * 100;
  e.info.success = success;
  e.info.episode_return = success ? 1.0 : 0.0;
  auto t = torch::arange(T, torch::kFloat32);
  e.obs["pos"] = torch::stack({torch::full({T}, float(tag)), t}, 1);
  auto rgb = torch::empty({T, 3, 4, 5}, torch::kUInt8);
  for (int64_t s = 0; s < T; ++s) rgb[s].fill_((tag * 16 + s) % 200);
  e.obs["rgb"] = rgb;
  if (discrete)
    e.actions = torch::arange(T, torch::kInt64) + tag * 1000;
  else
    e.actions = torch::stack({torch::full({T}, float(tag)), t}, 1) / 1000.0;
  e.rewards = torch::zeros({T}, torch::kFloat32);
  e.dones = torch::zeros({T}, torch::kBool);
  e.dones[T - 1] = true;
  e.terminal_obs["pos"] = torch::full({1, 2}, -1.0f);
  e.terminal_obs["rgb"] = torch::full({1, 3, 4, 5}, 255, torch::kUInt8);
  return e;
}

inline void write_store(const std::string& path, const std::vector<io::Episode>& episodes) {
  io::EpisodeWriterOptions o;
  o.fsync = false;
  io::EpisodeWriter w(path, o);
  for (const auto& e : episodes) w.append(e);
  w.close();
}

// A RoboMimic file with `lengths.size()` demos (demo_1, demo_2, ...): obs "robot0_eef_pos" float64
// [N,3] = (demo, t, 0), "agentview_image" uint8 [N,6,8,3] with channel c = c + 10 * demo; actions
// float64 [N,7] = demo / 100. Filter keys as given (demo names).
inline void write_robomimic(const std::string& path, const std::vector<int64_t>& lengths,
                            const std::map<std::string, std::vector<std::string>>& masks) {
  io::RoboMimicWriterOptions o;
  o.first_demo = 1;
  io::RoboMimicWriter w(path, R"({"env_name": "Lift", "env_version": "1.4.1", "type": 1, "env_kwargs": {}})", o);
  for (size_t i = 0; i < lengths.size(); ++i) {
    const int64_t N = lengths[i];
    const double d = static_cast<double>(i + 1);
    io::RoboMimicDemo demo;
    auto opt = torch::TensorOptions().dtype(torch::kFloat64);
    demo.obs["robot0_eef_pos"] =
        torch::stack({torch::full({N}, d, opt), torch::arange(N, opt), torch::zeros({N}, opt)}, 1);
    auto img = torch::empty({N, 6, 8, 3}, torch::kUInt8);
    for (int64_t c = 0; c < 3; ++c) img.select(3, c).fill_(static_cast<int64_t>(c + 10 * (i + 1)));
    demo.obs["agentview_image"] = img;
    demo.actions = torch::full({N, 7}, d / 100.0, opt);
    demo.rewards = torch::zeros({N}, opt);
    demo.dones = torch::zeros({N}, torch::kInt64);
    demo.dones[N - 1] = 1;
    w.add_demo(demo);
  }
  for (const auto& [k, v] : masks) w.add_filter_key(k, v);
  w.close();
}

// Overwrites the first element of row `row` of dataset `dset` (float32 or float64) in an HDF5 file with `value`.
inline void poke_value(const std::string& file, const std::string& dset, hsize_t row, double value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t d = f < 0 ? -1 : H5Dopen2(f, dset.c_str(), H5P_DEFAULT);
  if (d < 0) throw std::runtime_error("poke_value: cannot open " + file + ":" + dset + " read-write");
  const hid_t space = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> start(rank, 0), count(rank, 1);
  start[0] = row;
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  const hsize_t one = 1;
  const hid_t mem = H5Screate_simple(1, &one, nullptr);
  H5Dwrite(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, &value);
  H5Sclose(mem);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
}

// Adds mask/<key> as an empty array of fixed-length byte strings (robomimic tools can write one).
inline void add_empty_filter_key(const std::string& file, const std::string& key) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, 8);
  const hsize_t zero = 0;
  const hid_t space = H5Screate_simple(1, &zero, nullptr);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t d = H5Dcreate2(f, ("mask/" + key).c_str(), t, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Dclose(d);
  H5Pclose(lcpl);
  H5Sclose(space);
  H5Tclose(t);
  H5Fclose(f);
}

// "<file>" and "/episodes/..." of EpisodeReader::locate.
inline std::pair<std::string, std::string> split_location(const std::string& loc) {
  const auto colon = loc.rfind(':');
  return {loc.substr(0, colon), loc.substr(colon + 1)};
}

}  // namespace cec::testing
