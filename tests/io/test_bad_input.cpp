// Bad input for the episode store and RoboMimic files: every case is an InputError whose message
// names the file, the HDF5 key, what was expected and what was found. Broken files are made with
// the bare HDF5 API or by damaging bytes, never through the project's writer.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>

#include "cec/core/error.h"
#include "cec/io/episode_store.h"
#include "cec/io/robomimic.h"
#include "raw_h5.h"
#include "scratch.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using cec::InputError;
using cec::io::Episode;
using cec::io::EpisodeReader;
using cec::io::EpisodeWriter;
using cec::io::RoboMimicReader;

namespace {

// The message of the InputError `fn` throws (fails the test when it throws nothing or another type).
template <class Fn>
std::string input_error(Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("not an InputError: " << e.what());
  }
  FAIL("no error thrown");
  return "";
}

Episode small_episode(int64_t T = 4) {
  Episode ep;
  ep.obs["rgb"] = torch::zeros({T, 4, 4, 3}, torch::kUInt8);
  ep.obs["pos"] = torch::zeros({T, 3}, torch::kFloat32);
  ep.actions = torch::zeros({T}, torch::kInt64);
  ep.rewards = torch::zeros({T}, torch::kFloat32);
  ep.dones = torch::zeros({T}, torch::kBool);
  ep.info.task = "goal_maze";
  return ep;
}

// A committed one-episode store; returns the segment file.
std::string one_episode_store(const std::string& dir) {
  EpisodeWriter w(dir);
  w.append(small_episode());
  w.close();
  return dir + "/seg-00000000-00000000.h5";
}

void truncate_half(const std::string& file) { fs::resize_file(file, fs::file_size(file) / 2); }

void random_bytes(const std::string& file, size_t n) {
  std::mt19937 rng(7);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  for (size_t i = 0; i < n; ++i) out.put(static_cast<char>(rng() & 0xff));
}

}  // namespace

TEST_CASE("episode store rejects bad episodes on append, naming the key", "[io][bad]") {
  const std::string dir = cec::test::fresh_path("tmp_io/bad", "append");
  EpisodeWriter w(dir);
  auto msg = [&](const Episode& ep) { return input_error([&] { w.append(ep); }); };

  Episode ep = small_episode();
  ep.obs["pos"] = torch::zeros({5, 3});  // T + 1 rows
  std::string m = msg(ep);
  CHECK_THAT(m, Catch::Contains(dir) && Catch::Contains("episode 0/obs/pos") && Catch::Contains("[4,...]") &&
                    Catch::Contains("float32 [5,3]"));

  ep = small_episode();
  ep.actions = torch::zeros({4}, torch::kFloat64);  // neither int64 [T] nor float [T,A]
  CHECK_THAT(msg(ep), Catch::Contains("episode 0/actions") && Catch::Contains("int64 [4] or float32 [4,A]") &&
                          Catch::Contains("float64 [4]"));

  ep = small_episode();
  ep.obs["pos"][2][1] = std::nanf("");
  CHECK_THAT(msg(ep), Catch::Contains("episode 0/obs/pos") && Catch::Contains("finite") && Catch::Contains("step 2"));

  ep = small_episode();
  ep.actions = torch::zeros({4, 2});
  ep.actions[3][0] = std::numeric_limits<float>::infinity();
  CHECK_THAT(msg(ep), Catch::Contains("episode 0/actions") && Catch::Contains("NaN or inf at step 3"));

  CHECK_THAT(msg(small_episode(0)), Catch::Contains("episode 0") && Catch::Contains("length > 0") &&
                                        Catch::Contains("length 0"));

  ep = small_episode();
  ep.obs.clear();
  CHECK_THAT(msg(ep), Catch::Contains("episode 0/obs") && Catch::Contains("at least one observation key"));

  ep = small_episode();
  ep.obs["name"] = torch::zeros({4}, torch::kComplexFloat);
  CHECK_THAT(msg(ep), Catch::Contains("episode 0/obs/name"));

  // Nothing was committed by the failures.
  CHECK(w.size() == 0);
  CHECK(w.append(small_episode()) == 0);
}

TEST_CASE("episode store reader reports missing keys, wrong types, NaN and damaged files", "[io][bad]") {
  SECTION("missing observation key") {
    const std::string dir = cec::test::fresh_path("tmp_io/bad", "missing_key");
    one_episode_store(dir);
    EpisodeReader r(dir);
    CHECK_THAT(input_error([&] { r.read_obs(0, "depth"); }),
               Catch::Contains("/episodes/00000000/obs/depth") && Catch::Contains("pos, rgb") &&
                   Catch::Contains("missing"));
  }
  SECTION("dataset of the wrong dtype") {
    const std::string dir = cec::test::fresh_path("tmp_io/bad", "wrong_dtype");
    const std::string seg = one_episode_store(dir);
    hid_t f = H5Fopen(seg.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, "/episodes/00000000/rewards", H5P_DEFAULT);
    raw_h5::dataset(f, "/episodes/00000000/rewards", H5T_NATIVE_INT32, {4}, std::vector<int32_t>(4, 1));
    H5Fclose(f);
    CHECK_THAT(input_error([&] { EpisodeReader r(dir); }),
               Catch::Contains(seg) && Catch::Contains("/episodes/00000000/rewards") &&
                   Catch::Contains("float32 [4]") && Catch::Contains("int32 [4]"));
  }
  SECTION("dataset of the wrong shape") {
    const std::string dir = cec::test::fresh_path("tmp_io/bad", "wrong_shape");
    const std::string seg = one_episode_store(dir);
    hid_t f = H5Fopen(seg.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, "/episodes/00000000/obs/pos", H5P_DEFAULT);
    raw_h5::dataset(f, "/episodes/00000000/obs/pos", H5T_NATIVE_FLOAT, {3, 3}, std::vector<float>(9, 0.f));
    H5Fclose(f);
    CHECK_THAT(input_error([&] { EpisodeReader r(dir); }),
               Catch::Contains("/episodes/00000000/obs/pos") && Catch::Contains("[4,...]") &&
                   Catch::Contains("float32 [3,3]"));
  }
  SECTION("NaN stored in low-dim data and actions") {
    const std::string dir = cec::test::fresh_path("tmp_io/bad", "nan");
    const std::string seg = one_episode_store(dir);
    hid_t f = H5Fopen(seg.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    std::vector<float> pos(12, 0.f);
    pos[7] = std::nanf("");
    hid_t d = H5Dopen2(f, "/episodes/00000000/obs/pos", H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, pos.data());
    H5Dclose(d);
    H5Ldelete(f, "/episodes/00000000/actions", H5P_DEFAULT);
    std::vector<float> acts(8, 0.f);
    acts[5] = std::numeric_limits<float>::infinity();
    raw_h5::dataset(f, "/episodes/00000000/actions", H5T_NATIVE_FLOAT, {4, 2}, acts);
    H5Fclose(f);
    EpisodeReader r(dir);
    CHECK_THAT(input_error([&] { r.read_obs(0, "pos"); }),
               Catch::Contains("/episodes/00000000/obs/pos") && Catch::Contains("finite") &&
                   Catch::Contains("step 2"));
    CHECK_THAT(input_error([&] { r.read_obs(0, "pos", 1, 4); }), Catch::Contains("step 2"));
    CHECK_THAT(input_error([&] { r.read_actions(0); }),
               Catch::Contains("/episodes/00000000/actions") && Catch::Contains("step 2"));
  }
  SECTION("episode of length 0") {
    const std::string dir = cec::test::fresh_path("tmp_io/bad", "length0");
    const std::string seg = one_episode_store(dir);
    hid_t f = H5Fopen(seg.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t g = H5Gopen2(f, "/episodes/00000000", H5P_DEFAULT);
    H5Adelete(g, "length");
    raw_h5::attr_int(g, "length", 0);
    H5Gclose(g);
    H5Fclose(f);
    CHECK_THAT(input_error([&] { EpisodeReader r(dir); }),
               Catch::Contains("/episodes/00000000") && Catch::Contains("length > 0") && Catch::Contains("length 0"));
  }
  SECTION("missing attribute") {
    const std::string dir = cec::test::fresh_path("tmp_io/bad", "noattr");
    const std::string seg = one_episode_store(dir);
    hid_t f = H5Fopen(seg.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t g = H5Gopen2(f, "/episodes/00000000", H5P_DEFAULT);
    H5Adelete(g, "task");
    H5Gclose(g);
    H5Fclose(f);
    CHECK_THAT(input_error([&] { EpisodeReader r(dir); }),
               Catch::Contains("/episodes/00000000 attribute task") && Catch::Contains("missing"));
  }
  SECTION("file cut in half") {
    const std::string dir = cec::test::fresh_path("tmp_io/bad", "truncated");
    const std::string seg = one_episode_store(dir);
    truncate_half(seg);
    CHECK_THAT(input_error([&] { EpisodeReader r(dir); }),
               Catch::Contains(seg) && Catch::Contains("readable HDF5 file") && Catch::Contains("truncated"));
  }
  SECTION("random bytes") {
    const std::string dir = cec::test::fresh_path("tmp_io/bad", "random");
    const std::string seg = one_episode_store(dir);
    random_bytes(seg, 5000);
    CHECK_THAT(input_error([&] { EpisodeReader r(dir); }), Catch::Contains(seg) && Catch::Contains("HDF5"));
  }
  SECTION("corrupt image chunk is caught by the checksum") {
    const std::string dir = cec::test::fresh_path("tmp_io/bad", "bitflip");
    std::string seg;
    {
      EpisodeWriter w(dir);
      Episode ep = small_episode(64);
      ep.obs["rgb"] = torch::randint(0, 255, {64, 16, 16, 3}, torch::kUInt8);
      w.append(ep);
    }
    seg = dir + "/seg-00000000-00000000.h5";
    hid_t f = H5Fopen(seg.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t d = H5Dopen2(f, "/episodes/00000000/obs/rgb", H5P_DEFAULT);
    haddr_t offset = 0;
    hsize_t chunk_size = 0;
    const hsize_t origin[4] = {0, 0, 0, 0};
    unsigned mask = 0;
    H5Dget_chunk_storage_size(d, origin, &chunk_size);
    hid_t space = H5Dget_space(d);
    H5Dget_chunk_info(d, space, 0, nullptr, &mask, &offset, &chunk_size);
    H5Sclose(space);
    H5Dclose(d);
    H5Fclose(f);
    REQUIRE(chunk_size > 16);
    {
      std::fstream io(seg, std::ios::in | std::ios::out | std::ios::binary);
      io.seekp(static_cast<std::streamoff>(offset + chunk_size / 2));
      io.put('\x5a').put('\xa5').put('\x5a');
    }
    EpisodeReader r(dir);
    CHECK_THAT(input_error([&] { r.read_obs(0, "rgb"); }),
               Catch::Contains(seg) && Catch::Contains("/episodes/00000000/obs/rgb") && Catch::Contains("damaged"));
  }
  SECTION("not a store") {
    const std::string dir = cec::test::fresh_path("tmp_io/bad", "nostore");
    fs::create_directories(dir);
    CHECK_THAT(input_error([&] { EpisodeReader r(dir); }), Catch::Contains(dir) && Catch::Contains("episode store"));
  }
}

namespace {

// A valid one-demo low-dim RoboMimic file made with the bare HDF5 API, with hooks to break it.
struct Foreign {
  int64_t num_samples = 5;
  std::vector<hsize_t> action_dims{5, 7};
  double action_value = 0.25;
  double obs_nan_at = -1;          // flat index of a NaN in obs/object, or -1
  hid_t obs_type = H5T_NATIVE_DOUBLE;
  std::vector<std::string> mask{"demo_0"};
  bool data_group = true;
};

std::string write_foreign(const std::string& path, const Foreign& o) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t l = raw_h5::lcpl();
  if (o.data_group) {
    hid_t data = H5Gcreate2(f, "/data", l, H5P_DEFAULT, H5P_DEFAULT);
    raw_h5::attr_int(data, "total", o.num_samples);
    raw_h5::attr_vlen_string(data, "env_args", R"({"env_name": "Lift", "type": 1, "env_kwargs": {}})");
    H5Gclose(data);
    hid_t demo = H5Gcreate2(f, "/data/demo_0", l, H5P_DEFAULT, H5P_DEFAULT);
    raw_h5::attr_int(demo, "num_samples", o.num_samples);
    H5Gclose(demo);
    const hsize_t N = 5;
    size_t n_act = 1;
    for (hsize_t d : o.action_dims) n_act *= d;
    std::vector<double> acts(n_act, 0.0);
    if (n_act > 9) acts[9] = o.action_value;
    raw_h5::dataset(f, "/data/demo_0/actions", H5T_NATIVE_DOUBLE, o.action_dims, acts);
    raw_h5::dataset(f, "/data/demo_0/rewards", H5T_NATIVE_DOUBLE, {N}, std::vector<double>(N, 0.0));
    raw_h5::dataset(f, "/data/demo_0/dones", H5T_NATIVE_INT64, {N}, std::vector<int64_t>(N, 0));
    std::vector<double> obj(N * 10, 0.5);
    if (o.obs_nan_at >= 0) obj[static_cast<size_t>(o.obs_nan_at)] = std::nan("");
    if (o.obs_type == H5T_NATIVE_DOUBLE) {
      raw_h5::dataset(f, "/data/demo_0/obs/object", H5T_NATIVE_DOUBLE, {N, 10}, obj);
    } else {
      raw_h5::dataset(f, "/data/demo_0/obs/object", o.obs_type, {N, 10}, std::vector<int32_t>(N * 10, 1));
    }
    raw_h5::fixed_strings(f, "/mask/train", o.mask, 6);
  }
  H5Pclose(l);
  H5Fclose(f);
  return path;
}

}  // namespace

TEST_CASE("RoboMimic reader reports every kind of bad input with file and key", "[io][bad][robomimic]") {
  const std::string path = cec::test::fresh_path("tmp_io/bad", "rm.hdf5");
  SECTION("a valid foreign file loads") {
    RoboMimicReader r(write_foreign(path, {}));
    CHECK(r.read_actions("demo_0")[1][2].item<double>() == 0.25);
    CHECK(r.filter("train") == std::vector<std::string>{"demo_0"});
  }
  SECTION("actions outside [-1, 1]") {
    Foreign o;
    o.action_value = 1.5;
    RoboMimicReader r(write_foreign(path, o));
    CHECK_THAT(input_error([&] { r.read_actions("demo_0"); }),
               Catch::Contains(path) && Catch::Contains("/data/demo_0/actions") && Catch::Contains("[-1, 1]") &&
                   Catch::Contains("1.5 at step 1, dimension 2"));
  }
  SECTION("NaN in actions") {
    Foreign o;
    o.action_value = std::nan("");
    RoboMimicReader r(write_foreign(path, o));
    CHECK_THAT(input_error([&] { r.read_demo("demo_0"); }),
               Catch::Contains("/data/demo_0/actions") && Catch::Contains("finite"));
  }
  SECTION("NaN in low-dim obs") {
    Foreign o;
    o.obs_nan_at = 23;
    RoboMimicReader r(write_foreign(path, o));
    CHECK_THAT(input_error([&] { r.read_obs("demo_0", "object"); }),
               Catch::Contains("/data/demo_0/obs/object") && Catch::Contains("NaN or inf at step 2, element 3"));
  }
  SECTION("missing obs key") {
    RoboMimicReader r(write_foreign(path, {}));
    CHECK_THAT(input_error([&] { r.read_obs("demo_0", "robot0_eef_pos"); }),
               Catch::Contains("/data/demo_0/obs/robot0_eef_pos") && Catch::Contains("one of: object") &&
                   Catch::Contains("missing"));
    CHECK_THAT(input_error([&] { r.read_demo("demo_0", {"agentview_image"}); }),
               Catch::Contains("/data/demo_0/obs/agentview_image"));
  }
  SECTION("missing and empty filter keys") {
    Foreign o;
    o.mask = {};
    RoboMimicReader r(write_foreign(path, o));
    CHECK_THAT(input_error([&] { r.filter("train"); }),
               Catch::Contains("/mask/train") && Catch::Contains("non-empty") && Catch::Contains("empty filter key"));
    CHECK_THAT(input_error([&] { r.filter("valid"); }),
               Catch::Contains("/mask/valid") && Catch::Contains("one of: train") && Catch::Contains("missing"));
  }
  SECTION("filter key naming a demo that does not exist") {
    Foreign o;
    o.mask = {"demo_9"};
    RoboMimicReader r(write_foreign(path, o));
    CHECK_THAT(input_error([&] { r.filter("train"); }), Catch::Contains("/mask/train") && Catch::Contains("demo_9"));
  }
  SECTION("actions of the wrong shape") {
    Foreign o;
    o.action_dims = {4, 7};
    CHECK_THAT(input_error([&] { RoboMimicReader r(write_foreign(path, o)); }),
               Catch::Contains("/data/demo_0/actions") && Catch::Contains("float64 [5,7]") &&
                   Catch::Contains("float64 [4,7]"));
    o.action_dims = {5};
    CHECK_THAT(input_error([&] { RoboMimicReader r(write_foreign(path, o)); }),
               Catch::Contains("/data/demo_0/actions") && Catch::Contains("float64 [5]"));
  }
  SECTION("obs of the wrong dtype") {
    Foreign o;
    o.obs_type = H5T_NATIVE_INT32;
    CHECK_THAT(input_error([&] { RoboMimicReader r(write_foreign(path, o)); }),
               Catch::Contains("/data/demo_0/obs/object") && Catch::Contains("float64 low-dim") &&
                   Catch::Contains("int32 [5,10]"));
  }
  SECTION("demo of length 0") {
    Foreign o;
    o.num_samples = 0;
    CHECK_THAT(input_error([&] { RoboMimicReader r(write_foreign(path, o)); }),
               Catch::Contains("/data/demo_0 attribute num_samples") && Catch::Contains("length > 0"));
  }
  SECTION("missing data group") {
    Foreign o;
    o.data_group = false;
    CHECK_THAT(input_error([&] { RoboMimicReader r(write_foreign(path, o)); }),
               Catch::Contains(path) && Catch::Contains("/data") && Catch::Contains("missing"));
  }
  SECTION("file cut in half") {
    write_foreign(path, {});
    truncate_half(path);
    CHECK_THAT(input_error([&] { RoboMimicReader r(path); }),
               Catch::Contains(path) && Catch::Contains("truncated"));
  }
  SECTION("random bytes and missing file") {
    random_bytes(path, 4096);
    CHECK_THAT(input_error([&] { RoboMimicReader r(path); }), Catch::Contains(path) && Catch::Contains("HDF5"));
    CHECK_THAT(input_error([&] { RoboMimicReader r(path + ".nope"); }), Catch::Contains("no such file"));
  }
}

TEST_CASE("RoboMimic writer refuses bad demos and filter keys", "[io][bad][robomimic]") {
  const std::string path = cec::test::fresh_path("tmp_io/bad", "w.hdf5");
  cec::io::RoboMimicWriter w(path, R"({"env_name": "Lift", "type": 1, "env_kwargs": {}})");
  cec::io::RoboMimicDemo d;
  d.actions = torch::zeros({3, 7}, torch::kFloat64);
  d.actions[1][4] = -1.25;
  d.rewards = torch::zeros({3}, torch::kFloat64);
  d.dones = torch::zeros({3}, torch::kInt64);
  d.obs["object"] = torch::zeros({3, 10}, torch::kFloat64);
  CHECK_THAT(input_error([&] { w.add_demo(d); }),
             Catch::Contains("demo_0/actions") && Catch::Contains("[-1, 1]") && Catch::Contains("-1.25"));
  d.actions[1][4] = 0.0;
  d.obs["object"] = torch::zeros({2, 10}, torch::kFloat64);
  CHECK_THAT(input_error([&] { w.add_demo(d); }), Catch::Contains("demo_0/obs/object") && Catch::Contains("[3,D]"));
  d.obs["object"] = torch::zeros({3, 10}, torch::kFloat64);
  CHECK(w.add_demo(d) == "demo_0");
  CHECK_THAT(input_error([&] { w.add_filter_key("train", {}); }), Catch::Contains("/mask/train") && Catch::Contains("empty"));
  CHECK_THAT(input_error([&] { w.add_filter_key("train", {"demo_3"}); }), Catch::Contains("demo_3"));
}
