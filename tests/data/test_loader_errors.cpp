// Tests that every bad input reaching the loader is an InputError naming the file, the key, what
// was expected and what was found: missing obs keys, NaN/inf in files, float64 overflow,
// inconsistent observation types, too few episodes for C, bad options, RoboMimic inputs.
#include <catch2/catch.hpp>

#include "../curricula/fixtures.h"
#include "cec/core/error.h"
#include "cec/data/sequence_loader.h"

using namespace cec::data;
using cec::testing::TempDir;

namespace {

DataOptions one_level(const std::string& source) {
  DataOptions o;
  o.curriculum.name = "bad";
  o.curriculum.sources = {source};
  o.curriculum.levels.resize(1);
  o.loader.chunk_len = 4;
  o.loader.batch_size = 2;
  o.loader.c_min = 1;
  o.loader.c_max = 2;
  o.loader.threads = 0;
  return o;
}

std::vector<cec::io::Episode> few(int n, int64_t T = 3) {
  std::vector<cec::io::Episode> v;
  for (int i = 0; i < n; ++i) v.push_back(cec::testing::tagged_episode(i, T, "goal_maze", 5, i));
  return v;
}

}  // namespace

TEST_CASE("a missing observation key names the file, the episode and the keys present") {
  TempDir dir;
  cec::testing::write_store(dir / "s", few(2));
  auto o = one_level(dir / "s");
  o.loader.obs_keys = {"pos", "depth"};
  CHECK_THROWS_AS(make_loader(o, "cfg.yaml"), cec::InputError);
  CHECK_THROWS_WITH(make_loader(o, "cfg.yaml"), Catch::Contains(dir / "s") && Catch::Contains("obs/depth") &&
                                                    Catch::Contains("present: pos, rgb") && Catch::Contains("missing"));
}

TEST_CASE("NaN and inf written into a store by another tool stop the batch with the file and key") {
  TempDir dir;
  cec::testing::write_store(dir / "s", few(1, 4));
  // The reader is closed before writing: HDF5 refuses a read-write open of a file open read-only.
  const auto [file, group] = cec::testing::split_location(cec::io::EpisodeReader(dir / "s").locate(0));
  cec::testing::poke_value(file, group + "/obs/pos", 2, std::nan(""));
  auto o = one_level(dir / "s");
  o.loader.c_max = 1;
  for (int threads : {0, 2}) {
    o.loader.threads = threads;
    auto l = make_loader(o, "cfg.yaml");  // metadata is fine: the damage is found when data is read
    CHECK_THROWS_AS(l->next(), cec::InputError);
    CHECK_THROWS_WITH(l->next(), Catch::Contains("obs/pos") && Catch::Contains("finite") && Catch::Contains("step 2"));
  }
  TempDir dir2;
  cec::testing::write_store(dir2 / "s", few(1, 4));
  const auto [file2, group2] = cec::testing::split_location(cec::io::EpisodeReader(dir2 / "s").locate(0));
  cec::testing::poke_value(file2, group2 + "/obs/pos", 1, std::numeric_limits<double>::infinity());
  auto l = make_loader(one_level(dir2 / "s"), "cfg.yaml");
  CHECK_THROWS_WITH(l->next(), Catch::Contains("obs/pos") && Catch::Contains("step 1"));
}

TEST_CASE("RoboMimic: images become CHW, low-dim float32, actions float32 [T,7], float64 overflow is inf") {
  TempDir dir;
  const std::string f = dir / "mh.hdf5";
  cec::testing::write_robomimic(f, {3, 5}, {{"worse", {"demo_1"}}, {"better", {"demo_2"}}});
  DataOptions o = one_level(f);
  o.curriculum.levels.resize(2);
  o.curriculum.levels[0].filter_keys = {"worse"};
  o.curriculum.levels[1].filter_keys = {"better"};
  o.loader.c_max = 1;
  o.loader.batch_size = 1;
  auto l = make_loader(o, "cfg.yaml");
  const Batch b = l->next();
  REQUIRE(b.obs.at("agentview_image").sizes() == torch::IntArrayRef({1, 8, 3, 6, 8}));
  CHECK(b.obs.at("agentview_image").scalar_type() == torch::kUInt8);
  // Channel c of demo d holds c + 10 d: CHW keeps channels on axis 2.
  CHECK(b.obs.at("agentview_image")[0][4][2].max().item<int64_t>() == 2 + 20);
  CHECK(b.obs.at("robot0_eef_pos").scalar_type() == torch::kFloat32);
  CHECK(b.actions.sizes() == torch::IntArrayRef({1, 8, 7}));
  CHECK(b.actions[0][3][0].item<float>() == Approx(0.02));
  CHECK(b.prev_actions[0][3][0].item<float>() == Approx(0.01));  // across the level boundary
  CHECK(b.prev_actions[0][0].abs().sum().item<float>() == 0.0f);

  l.reset();
  cec::testing::poke_value(f, "data/demo_2/obs/robot0_eef_pos", 1, 1e300);
  auto bad = make_loader(o, "cfg.yaml");
  CHECK_THROWS_WITH(bad->next(), Catch::Contains("mh.hdf5") && Catch::Contains("demo_2 obs/robot0_eef_pos") &&
                                     Catch::Contains("inf at step 1"));
}

TEST_CASE("a RoboMimic demo of length 0 is an input error naming the file and demo") {
  TempDir dir;
  const std::string f = dir / "mh.hdf5";
  cec::testing::write_robomimic(f, {3, 3}, {});
  {
    const hid_t file = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t g = H5Gopen2(file, "data/demo_2", H5P_DEFAULT);
    const hid_t a = H5Aopen(g, "num_samples", H5P_DEFAULT);
    const int64_t zero = 0;
    H5Awrite(a, H5T_NATIVE_INT64, &zero);
    H5Aclose(a);
    H5Gclose(g);
    H5Fclose(file);
  }
  CHECK_THROWS_AS(make_loader(one_level(f), "cfg.yaml"), cec::InputError);
  CHECK_THROWS_WITH(make_loader(one_level(f), "cfg.yaml"), Catch::Contains("mh.hdf5") && Catch::Contains("demo_2"));
}

TEST_CASE("episodes whose observations differ in type are rejected before training") {
  TempDir dir;
  auto eps = few(2);
  eps[1].obs["rgb"] = torch::zeros({3, 3, 4, 6}, torch::kUInt8);
  eps[1].terminal_obs["rgb"] = torch::zeros({1, 3, 4, 6}, torch::kUInt8);
  cec::testing::write_store(dir / "s", eps);
  CHECK_THROWS_WITH(make_loader(one_level(dir / "s"), "cfg.yaml"),
                    Catch::Contains("episode 1 obs/rgb") && Catch::Contains("uint8 [3,4,5]") &&
                        Catch::Contains("uint8 [3,4,6]"));
  TempDir dir2;
  auto mixed = few(1);
  mixed.push_back(cec::testing::tagged_episode(1, 3, "goal_maze", 5, 1, true, false));
  cec::testing::write_store(dir2 / "s", mixed);
  CHECK_THROWS_WITH(make_loader(one_level(dir2 / "s"), "cfg.yaml"), Catch::Contains("episode 1 actions"));
}

TEST_CASE("options and C ranges the data cannot satisfy are input errors") {
  TempDir dir;
  cec::testing::write_store(dir / "s", few(2));
  auto o = one_level(dir / "s");
  o.loader.c_min = 3;
  o.loader.c_max = 4;
  CHECK_THROWS_WITH(make_loader(o, "cfg.yaml"),
                    Catch::Contains("cfg.yaml") && Catch::Contains("c_min = 3") && Catch::Contains("2 episodes"));
  o = one_level(dir / "s");
  o.loader.chunk_len = 0;
  CHECK_THROWS_WITH(make_loader(o, "cfg.yaml"), Catch::Contains("loader.chunk_len"));
  o = one_level(dir / "s");
  o.loader.hwc_keys = {"pos"};
  CHECK_THROWS_WITH(make_loader(o, "cfg.yaml"), Catch::Contains("hwc_keys"));
  o = one_level(dir / "s");
  o.curriculum.levels[0].difficulties = {7};
  CHECK_THROWS_WITH(make_loader(o, "cfg.yaml"), Catch::Contains("difficulty in {7}"));
}
