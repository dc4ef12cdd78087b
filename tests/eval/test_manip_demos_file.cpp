// `cec collect demos` output walked with the HDF5 C API (independently of cec's own reader): the
// RoboMimic layout, multi-human filter keys and the train/valid split.
#include <catch2/catch.hpp>
#include <hdf5.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "test_paths.h"

namespace {

std::string read_string_attr(hid_t obj, const char* name) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  REQUIRE(a >= 0);
  const hid_t t = H5Aget_type(a);
  std::string out;
  if (H5Tis_variable_str(t) > 0) {
    char* s = nullptr;
    const hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, H5T_VARIABLE);
    H5Tset_cset(mt, H5Tget_cset(t));  // HDF5 does not convert between character sets
    REQUIRE(H5Aread(a, mt, &s) >= 0);
    REQUIRE(s != nullptr);
    out = s;
    H5free_memory(s);
    H5Tclose(mt);
  } else {
    out.resize(H5Tget_size(t));
    H5Aread(a, t, out.data());
    out = out.c_str();
  }
  H5Tclose(t);
  H5Aclose(a);
  return out;
}

long long read_int_attr(hid_t obj, const char* name) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  REQUIRE(a >= 0);
  long long v = 0;
  H5Aread(a, H5T_NATIVE_LLONG, &v);
  H5Aclose(a);
  return v;
}

std::vector<hsize_t> dims(hid_t file, const std::string& path) {
  const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t s = H5Dget_space(d);
  std::vector<hsize_t> out(H5Sget_simple_extent_ndims(s));
  H5Sget_simple_extent_dims(s, out.data(), nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return out;
}

H5T_class_t type_class(hid_t file, const std::string& path, size_t* size) {
  const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  const hid_t t = H5Dget_type(d);
  const H5T_class_t c = H5Tget_class(t);
  *size = H5Tget_size(t);
  H5Tclose(t);
  H5Dclose(d);
  return c;
}

std::vector<double> read_doubles(hid_t file, const std::string& path) {
  const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  const hid_t s = H5Dget_space(d);
  std::vector<double> v(H5Sget_simple_extent_npoints(s));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
  return v;
}

std::vector<std::string> read_mask(hid_t file, const std::string& key) {
  const hid_t d = H5Dopen2(file, ("mask/" + key).c_str(), H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t t = H5Dget_type(d);
  REQUIRE(H5Tget_class(t) == H5T_STRING);
  REQUIRE(H5Tis_variable_str(t) == 0);  // fixed-length byte strings, as h5py writes np.bytes_
  const size_t len = H5Tget_size(t);
  const hid_t s = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(s);
  std::string buf(len * n, '\0');
  H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
  std::vector<std::string> out;
  for (hssize_t i = 0; i < n; ++i) out.emplace_back(std::string(buf.data() + i * len, len).c_str());
  H5Sclose(s);
  H5Tclose(t);
  H5Dclose(d);
  return out;
}

std::vector<std::string> children(hid_t group) {
  std::vector<std::string> out;
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr,
             [](hid_t, const char* name, const H5L_info_t*, void* op) -> herr_t {
               static_cast<std::vector<std::string>*>(op)->push_back(name);
               return 0;
             },
             &out);
  return out;
}

}  // namespace

TEST_CASE("cec collect demos writes a multi-human RoboMimic file", "[manip][cli]") {
  const std::string bin = std::string(CEC_BINARY_DIR) + "/cec";
  REQUIRE(std::filesystem::exists(bin));  // build the `cec` target first
  const std::string out = std::string(CEC_BINARY_DIR) + "/test_manip_demos.hdf5";
  std::filesystem::remove(out);
  const std::string cmd = bin + " collect demos lift --out " + out + " --n 12 --seed 3 --images > " +
                          std::string(CEC_BINARY_DIR) + "/test_manip_demos.log 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t data = H5Gopen2(f, "data", H5P_DEFAULT);
  REQUIRE(data >= 0);
  std::string env_args = read_string_attr(data, "env_args");
  // Compare without the JSON writer's spacing.
  env_args.erase(std::remove_if(env_args.begin(), env_args.end(), [](char c) { return c == ' '; }), env_args.end());
  CHECK(env_args.find("\"env_name\":\"Lift\"") != std::string::npos);
  CHECK(env_args.find("\"type\":1") != std::string::npos);
  CHECK(env_args.find("\"env_kwargs\"") != std::string::npos);
  const std::vector<std::string> demos = children(data);
  REQUIRE(demos.size() == 12);
  long long samples = 0;
  for (const auto& demo : demos) {
    INFO(demo);
    const std::string g = "data/" + demo;
    const hid_t dg = H5Gopen2(f, g.c_str(), H5P_DEFAULT);
    const long long n = read_int_attr(dg, "num_samples");
    CHECK(n >= 10);  // no operator solves Lift in fewer steps: shorter "demos" are reset glitches
    CHECK(read_string_attr(dg, "model_file").find("<mujoco") != std::string::npos);
    H5Gclose(dg);
    samples += n;
    CHECK(dims(f, g + "/actions") == std::vector<hsize_t>{hsize_t(n), 7});
    CHECK(dims(f, g + "/rewards") == std::vector<hsize_t>{hsize_t(n)});
    CHECK(dims(f, g + "/dones") == std::vector<hsize_t>{hsize_t(n)});
    CHECK(dims(f, g + "/states").size() == 2);
    for (const std::string o : {"obs", "next_obs"}) {
      CHECK(dims(f, g + "/" + o + "/robot0_eef_pos") == std::vector<hsize_t>{hsize_t(n), 3});
      CHECK(dims(f, g + "/" + o + "/robot0_eef_quat") == std::vector<hsize_t>{hsize_t(n), 4});
      CHECK(dims(f, g + "/" + o + "/robot0_gripper_qpos") == std::vector<hsize_t>{hsize_t(n), 2});
      CHECK(dims(f, g + "/" + o + "/object") == std::vector<hsize_t>{hsize_t(n), 10});
      for (const std::string cam : {"agentview_image", "robot0_eye_in_hand_image"}) {
        CHECK(dims(f, g + "/" + o + "/" + cam) == std::vector<hsize_t>{hsize_t(n), 84, 84, 3});
        size_t size = 0;
        CHECK(type_class(f, g + "/" + o + "/" + cam, &size) == H5T_INTEGER);
        CHECK(size == 1);
      }
      size_t size = 0;
      CHECK(type_class(f, g + "/" + o + "/object", &size) == H5T_FLOAT);
      CHECK(size == 8);
    }
    const std::vector<double> actions = read_doubles(f, g + "/actions");
    for (double a : actions) CHECK(std::abs(a) <= 1.0);
    const std::vector<double> dones = read_doubles(f, g + "/dones");
    CHECK(dones.back() == 1.0);
    // next_obs[t] is obs[t + 1].
    const std::vector<double> obs = read_doubles(f, g + "/obs/object");
    const std::vector<double> next = read_doubles(f, g + "/next_obs/object");
    for (size_t i = 0; i + 10 < obs.size(); ++i) CHECK(next[i] == obs[i + 10]);
    // The last next_obs is a solved Lift: the cube centre (object[2]) is above 0.84 m.
    CHECK(next[next.size() - 10 + 2] > 0.84);
  }
  CHECK(read_int_attr(data, "total") == samples);
  H5Gclose(data);

  const hid_t mask = H5Gopen2(f, "mask", H5P_DEFAULT);
  REQUIRE(mask >= 0);
  std::set<std::string> keys;
  for (const auto& k : children(mask)) keys.insert(k);
  H5Gclose(mask);
  const std::set<std::string> all(demos.begin(), demos.end());
  for (const std::string skill : {"worse", "okay", "better"}) {
    CHECK(read_mask(f, skill).size() == 4);
    for (const std::string i : {"1", "2"}) CHECK(read_mask(f, skill + "_operator_" + i).size() == 2);
  }
  CHECK(read_mask(f, "worse_okay").size() == 8);
  CHECK(read_mask(f, "okay_better").size() == 8);
  CHECK(read_mask(f, "worse_better").size() == 8);
  const auto train = read_mask(f, "train"), valid = read_mask(f, "valid");
  CHECK(train.size() + valid.size() == 12);
  std::set<std::string> both(train.begin(), train.end());
  for (const auto& v : valid) CHECK(both.insert(v).second);  // disjoint
  CHECK(both == all);
  CHECK(keys.count("better_train") == 1);
  for (const auto& k : keys) {
    for (const auto& d : read_mask(f, k)) CHECK(all.count(d) == 1);
    if (k.size() > 6 && k.substr(k.size() - 6) == "_train")
      for (const auto& d : read_mask(f, k)) CHECK(std::find(valid.begin(), valid.end(), d) == valid.end());
  }
  H5Fclose(f);
}
