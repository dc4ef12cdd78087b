// RoboMimic files: the writer's layout walked with the bare HDF5 API, foreign files (written with
// the HDF5 C API here, and by h5py where installed) read by the project's reader.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "cec/io/robomimic.h"
#include "raw_h5.h"
#include "scratch.h"
#include "test_paths.h"
#include "skip.h"

namespace fs = std::filesystem;
using cec::io::RoboMimicDemo;
using cec::io::RoboMimicReader;
using cec::io::RoboMimicWriter;

namespace {

const char* const kEnvArgs = R"({"env_name": "Lift", "env_version": "1.4.1", "type": 1, "env_kwargs": {"control_freq": 20}})";

RoboMimicDemo make_demo(int64_t k, bool images) {
  const int64_t N = 4 + k;
  RoboMimicDemo d;
  d.actions = torch::linspace(-1, 1, N * 7, torch::kFloat64).view({N, 7}) * (1.0 / (1 + k));
  d.rewards = torch::zeros({N}, torch::kFloat64);
  d.rewards[N - 1] = 1.0;
  d.dones = torch::zeros({N}, torch::kInt64);
  d.dones[N - 1] = 1;
  d.states = torch::arange(N * 5, torch::kFloat64).view({N, 5}) + 100.0 * k;
  d.obs["robot0_eef_pos"] = torch::arange(N * 3, torch::kFloat64).view({N, 3}) * 0.01 + k;
  d.obs["robot0_eef_quat"] = torch::ones({N, 4}, torch::kFloat64) * 0.5;
  d.obs["object"] = torch::arange(N * 10, torch::kFloat64).view({N, 10}) - k;
  if (images) {
    d.obs["agentview_image"] = ((torch::arange(N * 84 * 84 * 3) * 3 + k) % 251).view({N, 84, 84, 3}).to(torch::kUInt8);
  }
  for (const auto& [key, t] : d.obs) d.next_obs[key] = t + 1;
  d.model_file = k == 0 ? "<mujoco model=\"base\"></mujoco>" : "";
  return d;
}

}  // namespace

TEST_CASE("a RoboMimic file the project writes has exactly the documented layout", "[io][robomimic]") {
  const std::string path = cec::test::fresh_path("tmp_io", "layout.hdf5");
  std::vector<RoboMimicDemo> demos;
  {
    RoboMimicWriter w(path, kEnvArgs);
    for (int64_t k = 0; k < 3; ++k) {
      demos.push_back(make_demo(k, true));
      CHECK(w.add_demo(demos.back()) == "demo_" + std::to_string(k));
    }
    w.add_filter_key("worse", {"demo_0"});
    w.add_filter_key("better", {"demo_1", "demo_2"});
    CHECK_FALSE(fs::exists(path));  // appears on close only
    w.close();
  }
  REQUIRE(fs::exists(path));
  CHECK_FALSE(fs::exists(path + ".tmp"));

  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  CHECK(raw_h5::links(f, "/") == std::vector<std::string>{"data", "mask"});
  hid_t data = H5Gopen2(f, "/data", H5P_DEFAULT);
  CHECK(raw_h5::attrs(data) == std::vector<std::string>{"env_args", "total"});
  int64_t total = 0;
  hid_t a = H5Aopen(data, "total", H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_INT64, &total);
  hid_t at = H5Aget_type(a);
  CHECK(H5Tget_class(at) == H5T_INTEGER);
  H5Tclose(at);
  H5Aclose(a);
  CHECK(total == 4 + 5 + 6);
  a = H5Aopen(data, "env_args", H5P_DEFAULT);
  at = H5Aget_type(a);
  CHECK(H5Tget_class(at) == H5T_STRING);
  CHECK(H5Tis_variable_str(at) > 0);  // as h5py writes a Python str:
  CHECK(H5Tget_cset(at) == H5T_CSET_UTF8);  // variable-length UTF-8
  hid_t mem = H5Tcopy(H5T_C_S1);
  H5Tset_size(mem, H5T_VARIABLE);
  H5Tset_cset(mem, H5T_CSET_UTF8);  // HDF5 does not convert between character sets
  char* env = nullptr;
  REQUIRE(H5Aread(a, mem, &env) >= 0);
  REQUIRE(env != nullptr);
  CHECK(std::string(env) == kEnvArgs);
  H5free_memory(env);
  H5Tclose(mem);
  H5Tclose(at);
  H5Aclose(a);
  H5Gclose(data);
  CHECK(raw_h5::links(f, "/data") == std::vector<std::string>{"demo_0", "demo_1", "demo_2"});
  for (int64_t k = 0; k < 3; ++k) {
    const std::string g = "/data/demo_" + std::to_string(k);
    const hsize_t N = static_cast<hsize_t>(4 + k);
    INFO(g);
    hid_t demo = H5Gopen2(f, g.c_str(), H5P_DEFAULT);
    CHECK(raw_h5::attrs(demo) == (k == 0 ? std::vector<std::string>{"model_file", "num_samples"}
                                         : std::vector<std::string>{"num_samples"}));
    int64_t n = 0;
    a = H5Aopen(demo, "num_samples", H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_INT64, &n);
    H5Aclose(a);
    CHECK(n == static_cast<int64_t>(N));
    H5Gclose(demo);
    CHECK(raw_h5::links(f, g) ==
          std::vector<std::string>{"actions", "dones", "next_obs", "obs", "rewards", "states"});
    CHECK(raw_h5::dims(f, g + "/actions") == std::vector<hsize_t>{N, 7});
    CHECK(raw_h5::type_of(f, g + "/actions") == std::make_pair(H5T_FLOAT, size_t{8}));
    CHECK(raw_h5::dims(f, g + "/rewards") == std::vector<hsize_t>{N});
    CHECK(raw_h5::type_of(f, g + "/rewards") == std::make_pair(H5T_FLOAT, size_t{8}));
    CHECK(raw_h5::dims(f, g + "/dones") == std::vector<hsize_t>{N});
    CHECK(raw_h5::type_of(f, g + "/dones") == std::make_pair(H5T_INTEGER, size_t{8}));
    CHECK(raw_h5::dims(f, g + "/states") == std::vector<hsize_t>{N, 5});
    for (const std::string grp : {"/obs", "/next_obs"}) {
      CHECK(raw_h5::links(f, g + grp) ==
            std::vector<std::string>{"agentview_image", "object", "robot0_eef_pos", "robot0_eef_quat"});
      CHECK(raw_h5::dims(f, g + grp + "/agentview_image") == std::vector<hsize_t>{N, 84, 84, 3});
      CHECK(raw_h5::type_of(f, g + grp + "/agentview_image") == std::make_pair(H5T_INTEGER, size_t{1}));
      CHECK(raw_h5::dims(f, g + grp + "/robot0_eef_pos") == std::vector<hsize_t>{N, 3});
      CHECK(raw_h5::type_of(f, g + grp + "/robot0_eef_pos") == std::make_pair(H5T_FLOAT, size_t{8}));
      CHECK(raw_h5::dims(f, g + grp + "/object") == std::vector<hsize_t>{N, 10});
    }
    // Values: the actions as written.
    std::vector<double> acts(N * 7);
    hid_t d = H5Dopen2(f, (g + "/actions").c_str(), H5P_DEFAULT);
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, acts.data());
    H5Dclose(d);
    const auto& want = demos[static_cast<size_t>(k)].actions;
    for (hsize_t i = 0; i < N * 7; ++i) REQUIRE(acts[i] == want.view({-1})[static_cast<int64_t>(i)].item<double>());
  }
  // Filter keys are arrays of fixed-length byte strings.
  CHECK(raw_h5::links(f, "/mask") == std::vector<std::string>{"better", "worse"});
  hid_t d = H5Dopen2(f, "/mask/better", H5P_DEFAULT);
  hid_t t = H5Dget_type(d);
  CHECK(H5Tget_class(t) == H5T_STRING);
  CHECK(H5Tis_variable_str(t) == 0);
  const size_t width = H5Tget_size(t);
  std::vector<char> buf(2 * width);
  H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
  CHECK(std::string(buf.data(), strnlen(buf.data(), width)) == "demo_1");
  CHECK(std::string(buf.data() + width, strnlen(buf.data() + width, width)) == "demo_2");
  H5Tclose(t);
  H5Dclose(d);
  H5Fclose(f);

  // The project's reader gives back what was written; images turn CHW on demand.
  RoboMimicReader r(path);
  CHECK(r.total() == 15);
  CHECK(r.env_args() == kEnvArgs);
  CHECK(r.action_dim() == 7);
  CHECK(r.filter("better") == std::vector<std::string>{"demo_1", "demo_2"});
  cec::io::RoboMimicReadOptions chw;
  chw.image_chw = true;
  const torch::Tensor img = r.read_obs("demo_1", "agentview_image", 0, -1, chw);
  CHECK(img.sizes() == torch::IntArrayRef({5, 3, 84, 84}));
  CHECK(torch::equal(img, demos[1].obs.at("agentview_image").permute({0, 3, 1, 2})));
  CHECK(torch::equal(r.read_obs("demo_1", "agentview_image"), demos[1].obs.at("agentview_image")));
  chw.next_obs = true;
  const RoboMimicDemo back = r.read_demo("demo_2", {"object", "robot0_eef_pos"}, chw);
  CHECK(back.obs.size() == 2);
  CHECK(torch::equal(back.obs.at("object"), demos[2].obs.at("object")));
  CHECK(torch::equal(back.next_obs.at("robot0_eef_pos"), demos[2].next_obs.at("robot0_eef_pos")));
  CHECK(torch::equal(back.actions, demos[2].actions));
  CHECK(torch::equal(back.states, demos[2].states));
  CHECK(torch::equal(back.dones, demos[2].dones));
  CHECK(r.model_file("demo_0") == demos[0].model_file);
  cec::io::RoboMimicReadOptions f32;
  f32.lowdim_float32 = true;
  CHECK(r.read_obs("demo_0", "object", 1, 3, f32).scalar_type() == torch::kFloat32);
}

TEST_CASE("a RoboMimic file written with the bare HDF5 API loads, demos in integer order", "[io][robomimic]") {
  const std::string path = cec::test::fresh_path("tmp_io", "foreign.hdf5");
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t l = raw_h5::lcpl();
  hid_t data = H5Gcreate2(f, "/data", l, H5P_DEFAULT, H5P_DEFAULT);
  int64_t total = 0;
  for (int n : {10, 2, 1}) {
    const std::string g = "/data/demo_" + std::to_string(n);
    const hsize_t N = static_cast<hsize_t>(n + 1);
    hid_t demo = H5Gcreate2(f, g.c_str(), l, H5P_DEFAULT, H5P_DEFAULT);
    raw_h5::attr_int(demo, "num_samples", static_cast<int64_t>(N));
    H5Gclose(demo);
    std::vector<double> acts(N * 7, 0.5 * (n % 2 ? 1 : -1)), zeros(N, 0.0), pos(N * 3, n);
    raw_h5::dataset(f, g + "/actions", H5T_NATIVE_DOUBLE, {N, 7}, acts);
    raw_h5::dataset(f, g + "/rewards", H5T_NATIVE_DOUBLE, {N}, zeros);
    raw_h5::dataset(f, g + "/dones", H5T_NATIVE_DOUBLE, {N}, zeros);
    raw_h5::dataset(f, g + "/obs/robot0_eef_pos", H5T_NATIVE_DOUBLE, {N, 3}, pos);
    std::vector<uint8_t> img(N * 8 * 8 * 3);
    for (size_t i = 0; i < img.size(); ++i) img[i] = static_cast<uint8_t>(i * 13 + n);
    raw_h5::dataset(f, g + "/obs/agentview_image", H5T_NATIVE_UINT8, {N, 8, 8, 3}, img);
    total += static_cast<int64_t>(N);
  }
  raw_h5::attr_int(data, "total", total);
  raw_h5::attr_vlen_string(data, "env_args", kEnvArgs);
  H5Gclose(data);
  raw_h5::fixed_strings(f, "/mask/train", {"demo_10", "demo_1"}, 7);
  H5Pclose(l);
  H5Fclose(f);

  RoboMimicReader r(path);
  REQUIRE(r.demos().size() == 3);
  CHECK(r.demos()[0].name == "demo_1");
  CHECK(r.demos()[1].name == "demo_2");
  CHECK(r.demos()[2].name == "demo_10");
  CHECK(r.demo("demo_10").num_samples == 11);
  CHECK(r.filter("train") == std::vector<std::string>{"demo_1", "demo_10"});
  CHECK(r.obs_specs().at("agentview_image").shape == std::vector<int64_t>{8, 8, 3});
  CHECK(r.read_obs("demo_2", "robot0_eef_pos").eq(2.0).all().item<bool>());
  const torch::Tensor img = r.read_obs("demo_10", "agentview_image");
  CHECK(img[0][0][0][1].item<int>() == (1 * 13 + 10) % 256);
  CHECK(r.read_actions("demo_1").eq(0.5).all().item<bool>());
  CHECK(r.read_demo("demo_2").dones.scalar_type() == torch::kInt64);
}

TEST_CASE("a RoboMimic file written by h5py loads", "[io][robomimic][h5py]") {
  // Debian's python3-h5py lives with the system interpreter, which may not be first on PATH.
  std::string python;
  for (const char* candidate : {"/usr/bin/python3", "python3"}) {
    if (std::system((std::string(candidate) + " -c 'import h5py, numpy' > /dev/null 2>&1").c_str()) == 0) {
      python = candidate;
      break;
    }
  }
  if (python.empty()) {
    CEC_SKIP("setup", "python3-h5py is not installed: the h5py cross-check did not run");
  }
  const std::string dir = cec::test::fresh_path("tmp_io", "h5py");
  fs::create_directories(dir);
  const std::string path = dir + "/mh.hdf5";
  const std::string script = dir + "/write.py";
  std::ofstream(script) << R"PY(
import json, sys
import h5py, numpy as np
with h5py.File(sys.argv[1], "w") as f:
    data = f.create_group("data")
    total = 0
    for n in [0, 1, 2, 11]:
        N = 3 + n
        g = data.create_group("demo_%d" % n)
        g.attrs["num_samples"] = N
        g.create_dataset("actions", data=np.clip(np.linspace(-1.5, 1.5, N * 7).reshape(N, 7), -1, 1))
        g.create_dataset("rewards", data=np.arange(N, dtype=np.float64) / N)
        g.create_dataset("dones", data=(np.arange(N) == N - 1).astype(np.int64))
        g.create_dataset("states", data=np.ones((N, 4)) * n)
        for grp in ["obs", "next_obs"]:
            g.create_dataset(grp + "/robot0_eef_pos", data=np.arange(N * 3, dtype=np.float64).reshape(N, 3) + n)
            img = (np.arange(N * 84 * 84 * 3) % 256).astype(np.uint8).reshape(N, 84, 84, 3)
            g.create_dataset(grp + "/agentview_image", data=img, compression="gzip")
        total += N
    data.attrs["total"] = total
    data.attrs["env_args"] = json.dumps({"env_name": "Lift", "env_version": "1.4.1", "type": 1, "env_kwargs": {}}, indent=4)
    f.create_dataset("mask/worse", data=np.array(["demo_11", "demo_0"], dtype="S"))
    f.create_dataset("mask/better", data=np.array(["demo_2"], dtype="S"))
)PY";
  REQUIRE(std::system((python + " " + script + " " + path).c_str()) == 0);
  RoboMimicReader r(path);
  REQUIRE(r.demos().size() == 4);
  CHECK(r.demos().back().name == "demo_11");
  CHECK(r.total() == 3 + 4 + 5 + 14);
  CHECK(r.env_args().find("\"env_name\": \"Lift\"") != std::string::npos);
  CHECK(r.filter("worse") == std::vector<std::string>{"demo_0", "demo_11"});
  CHECK(r.filter_keys() == std::vector<std::string>{"better", "worse"});
  const RoboMimicDemo d = r.read_demo("demo_11", {"robot0_eef_pos", "agentview_image"});
  CHECK(d.actions.sizes() == torch::IntArrayRef({14, 7}));
  CHECK(d.actions[0][0].item<double>() == -1.0);
  CHECK(d.obs.at("robot0_eef_pos")[1][2].item<double>() == 5.0 + 11.0);
  CHECK(d.obs.at("agentview_image").sizes() == torch::IntArrayRef({14, 84, 84, 3}));
  CHECK(d.obs.at("agentview_image")[0][0][1][0].item<int>() == 3);
  CHECK(d.dones[13].item<int64_t>() == 1);
  CHECK(d.states.eq(11.0).all().item<bool>());

  // The other way round: h5py reads a file the project wrote the way robomimic's dataset class
  // does (json env_args, mask entries decoded from bytes, demos sorted by number).
  const std::string ours = dir + "/ours.hdf5";
  {
    RoboMimicWriter w(ours, kEnvArgs);
    for (int64_t k = 0; k < 12; ++k) w.add_demo(make_demo(k % 3, true));
    w.add_filter_key("okay", {"demo_10", "demo_2"});
    w.close();
  }
  const std::string check = dir + "/check.py";
  std::ofstream(check) << R"PY(
import json, sys
import h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    env = json.loads(f["data"].attrs["env_args"])
    assert env["env_name"] == "Lift" and env["type"] == 1, env
    demos = sorted(f["data"].keys(), key=lambda x: int(x[5:]))
    assert demos == ["demo_%d" % i for i in range(12)], demos
    assert int(f["data"].attrs["total"]) == sum(int(f["data/" + d].attrs["num_samples"]) for d in demos)
    keys = [e.decode("utf-8") for e in np.array(f["mask/okay"][:])]
    assert keys == ["demo_10", "demo_2"], keys
    g = f["data/demo_0"]
    assert g["actions"].dtype == np.float64 and g["actions"].shape == (4, 7)
    assert g["obs/agentview_image"].dtype == np.uint8 and g["obs/agentview_image"].shape == (4, 84, 84, 3)
    assert g["obs/robot0_eef_pos"].dtype == np.float64
    assert np.all(np.abs(g["actions"][:]) <= 1.0)
    assert g.attrs["model_file"].startswith("<mujoco")
    assert g["next_obs/object"].shape == (4, 10)
print("ok")
)PY";
  CHECK(std::system((python + " " + check + " " + ours).c_str()) == 0);
}
