// The HDF5 layer (cec/io/h5.h) directly: every tensor dtype written and read back (whole, by row
// range, converted, chunked and compressed), what HDF5 stored checked with the bare C API, the
// dataset descriptions, attributes and string datasets, paths; and hand-made files (bare C API)
// with wrong shapes or types giving errors that name the file and the dataset. The episode store
// and RoboMimic files built on it are tested in test_episode_store.cpp, test_robomimic.cpp and
// test_bad_input.cpp.
#include <catch2/catch.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "cec/core/error.h"
#include "cec/io/h5.h"
#include "raw_h5.h"
#include "scratch.h"
#include "test_paths.h"

namespace fs = std::filesystem;
namespace h5 = cec::io::h5;

namespace {

template <class Fn>
std::string error_of(Fn&& fn) {
  try {
    fn();
  } catch (const cec::Error& e) {
    return e.what();
  }
  return "no error";
}

// Values of each dtype including its extremes, shape [5, 2, 3].
torch::Tensor sample(torch::ScalarType dtype) {
  auto t = torch::arange(30, torch::kFloat64).view({5, 2, 3});
  if (dtype == torch::kBool) return (t.remainder(3) == 1);
  if (dtype == torch::kFloat32 || dtype == torch::kFloat64) {
    t = (t - 14.5) * 0.37;
    t[0][0][0] = std::numeric_limits<double>::infinity();
    t[0][0][1] = -0.0;
    t[0][0][2] = 1e-30;
    return t.to(dtype);
  }
  auto out = (t - (dtype == torch::kUInt8 ? 0 : 15)).to(dtype);
  // The type's own min and max in the first row.
  const auto info = [&]() -> std::pair<int64_t, int64_t> {
    switch (dtype) {
      case torch::kUInt8: return {0, 255};
      case torch::kInt8: return {-128, 127};
      case torch::kInt16: return {-32768, 32767};
      case torch::kInt32: return {std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::max()};
      default: return {std::numeric_limits<int64_t>::min(), std::numeric_limits<int64_t>::max()};
    }
  }();
  out[0][0][0] = info.first;
  out[0][0][1] = info.second;
  return out;
}

bool same(const torch::Tensor& a, const torch::Tensor& b) {
  if (a.scalar_type() != b.scalar_type() || a.sizes() != b.sizes()) return false;
  // Bitwise for floats as well: -0.0 and inf must survive.
  return torch::equal(a.contiguous().view({-1}).view(torch::kUInt8), b.contiguous().view({-1}).view(torch::kUInt8));
}

}  // namespace

TEST_CASE("h5: every dtype round-trips, whole and by rows, in every storage layout", "[h5]") {
  const std::string path = cec::test::fresh_path("tmp_io/h5", "dtypes.h5");
  const std::vector<torch::ScalarType> dtypes{torch::kUInt8,   torch::kInt8,    torch::kInt16, torch::kInt32,
                                              torch::kInt64,   torch::kFloat32, torch::kFloat64, torch::kBool};
  std::vector<h5::WriteOptions> layouts(4);
  layouts[1].chunked = true;
  layouts[1].chunk_bytes = 7;  // a chunk of one row
  layouts[2].deflate_level = 4;
  layouts[3].fletcher32 = true;
  {
    h5::File f = h5::create_file(path, true);
    for (auto dt : dtypes)
      for (size_t l = 0; l < layouts.size(); ++l)
        h5::write_dataset(f, "/" + cec::core::dtype_name(dt) + "/layout" + std::to_string(l), sample(dt), layouts[l]);
    h5::write_dataset(f, "/empty", torch::zeros({0, 4}, torch::kFloat32));
    h5::close_file(f);
  }
  const h5::File f = h5::open_file(path);
  for (auto dt : dtypes)
    for (size_t l = 0; l < layouts.size(); ++l) {
      const std::string key = "/" + cec::core::dtype_name(dt) + "/layout" + std::to_string(l);
      INFO(key);
      const torch::Tensor want = sample(dt);
      CHECK(same(h5::read_rows(f, key, 0, -1), want));
      CHECK(same(h5::read_rows(f, key, 1, 4), want.narrow(0, 1, 3)));
      CHECK(h5::read_rows(f, key, 2, 2).sizes() == torch::IntArrayRef({0, 2, 3}));
      const h5::Handle d = h5::open_dataset(f, key);
      const h5::DatasetDesc desc = h5::describe(f, d, key);
      CHECK(desc.dims == std::vector<int64_t>{5, 2, 3});
      REQUIRE(desc.dtype.has_value());
      CHECK(*desc.dtype == dt);
      CHECK(desc.per_step() == cec::core::ArraySpec{*cec::core::from_torch(dt), {2, 3}});
    }
  // Converted on read by HDF5: integers to float64 and float64 to float32 equal torch's casts.
  CHECK(torch::equal(h5::read_rows(f, "/int32/layout0", 0, -1, torch::kFloat64), sample(torch::kInt32).to(torch::kFloat64)));
  CHECK(torch::equal(h5::read_rows(f, "/float64/layout2", 1, 5, torch::kFloat32),
                     sample(torch::kFloat64).narrow(0, 1, 4).to(torch::kFloat32)));
  CHECK(h5::read_rows(f, "/empty", 0, -1).sizes() == torch::IntArrayRef({0, 4}));
}

TEST_CASE("h5: what is stored, seen through the bare C API", "[h5]") {
  const std::string path = cec::test::fresh_path("tmp_io/h5", "stored.h5");
  {
    h5::File f = h5::create_file(path, false);
    h5::write_dataset(f, "/g/u8", sample(torch::kUInt8));
    h5::write_dataset(f, "/g/f64", sample(torch::kFloat64), {4, true, false, 1 << 20});
    h5::write_dataset(f, "/g/b", sample(torch::kBool));
    h5::close_file(f);
  }
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  CHECK(raw_h5::links(f, "/g") == std::vector<std::string>{"b", "f64", "u8"});
  CHECK(raw_h5::dims(f, "/g/u8") == std::vector<hsize_t>{5, 2, 3});
  CHECK(raw_h5::type_of(f, "/g/u8") == std::make_pair(H5T_INTEGER, size_t{1}));
  CHECK(raw_h5::type_of(f, "/g/f64") == std::make_pair(H5T_FLOAT, size_t{8}));
  CHECK(raw_h5::type_of(f, "/g/b") == std::make_pair(H5T_ENUM, size_t{1}));  // h5py's bool
  // The deflated dataset is chunked with the deflate filter, and its values read back raw.
  const hid_t d = H5Dopen2(f, "/g/f64", H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(d);
  CHECK(H5Pget_layout(dcpl) == H5D_CHUNKED);
  bool deflate = false;
  for (int i = 0; i < H5Pget_nfilters(dcpl); ++i) {
    unsigned flags = 0;
    size_t n = 0;
    deflate |= H5Pget_filter2(dcpl, static_cast<unsigned>(i), &flags, &n, nullptr, 0, nullptr, nullptr) == H5Z_FILTER_DEFLATE;
  }
  CHECK(deflate);
  std::vector<double> raw(30);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data());
  const auto want = sample(torch::kFloat64).contiguous();
  for (int i = 0; i < 30; ++i) CHECK(std::memcmp(&raw[i], want.data_ptr<double>() + i, 8) == 0);
  H5Pclose(dcpl);
  H5Dclose(d);
  H5Fclose(f);
}

TEST_CASE("h5: hand-made datasets of the wrong shape or type are errors naming file and dataset", "[h5]") {
  const std::string path = cec::test::fresh_path("tmp_io/h5", "wrong.h5");
  {
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    // A scalar where a per-step array is expected.
    const hid_t space = H5Screate(H5S_SCALAR), lcpl = raw_h5::lcpl();
    const hid_t d = H5Dcreate2(f, "/data/actions_scalar", H5T_NATIVE_DOUBLE, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    const double v = 1.5;
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v);
    H5Dclose(d);
    H5Pclose(lcpl);
    H5Sclose(space);
    raw_h5::dataset<double>(f, "/data/rewards", H5T_NATIVE_DOUBLE, {4}, {0, 1, 2, 3});
    raw_h5::fixed_strings(f, "/data/names", {"a", "bb"}, 4);
    raw_h5::dataset<uint16_t>(f, "/data/u16", H5T_NATIVE_UINT16, {2, 2}, {1, 2, 3, 4});
    // IEEE half precision, built from float32 (HDF5 1.10 predefines no 16-bit float).
    const hid_t half = H5Tcopy(H5T_IEEE_F32LE);
    H5Tset_fields(half, 15, 10, 5, 0, 10);
    H5Tset_size(half, 2);
    H5Tset_ebias(half, 15);
    const std::vector<uint16_t> bits{0x3C00, 0x4000};  // 1.0, 2.0 in IEEE half
    raw_h5::dataset<uint16_t>(f, "/data/half", half, {2}, bits);
    H5Tclose(half);
    H5Fclose(f);
  }
  const h5::File f = h5::open_file(path);
  std::string e = error_of([&] { h5::read_rows(f, "/data/actions_scalar", 0, -1); });
  CHECK_THAT(e, Catch::Contains(path) && Catch::Contains("/data/actions_scalar") &&
                    Catch::Contains("an array with a time axis") && Catch::Contains("a scalar dataset"));
  e = error_of([&] { h5::read_rows(f, "/data/rewards", 2, 9); });  // more rows than stored
  CHECK_THAT(e, Catch::Contains(path) && Catch::Contains("/data/rewards") && Catch::Contains("rows [2, 9) outside [0, 4)"));
  e = error_of([&] { h5::read_rows(f, "/data/rewards", 3, 2); });
  CHECK_THAT(e, Catch::Contains("/data/rewards") && Catch::Contains("rows [3, 2)"));
  e = error_of([&] { h5::read_rows(f, "/data/names", 0, -1); });
  CHECK_THAT(e, Catch::Contains("/data/names") && Catch::Contains("a numeric dataset") && Catch::Contains("string"));
  e = error_of([&] { h5::read_rows(f, "/data/u16", 0, -1); });
  CHECK_THAT(e, Catch::Contains("/data/u16") && Catch::Contains("a numeric dataset") && Catch::Contains("uint16"));
  e = error_of([&] { h5::read_rows(f, "/data", 0, -1); });
  CHECK_THAT(e, Catch::Contains(path + ": /data: expected a dataset, found a group"));
  e = error_of([&] { h5::read_rows(f, "/data/obs/missing", 0, -1); });
  CHECK_THAT(e, Catch::Contains("/data/obs/missing: expected a dataset, found missing"));
  e = error_of([&] { h5::open_group(f, "/data/rewards"); });
  CHECK_THAT(e, Catch::Contains("/data/rewards: expected a group, found a dataset"));
  e = error_of([&] { h5::read_strings(f, "/data/rewards"); });
  CHECK_THAT(e, Catch::Contains("/data/rewards") && Catch::Contains("an array of byte strings") &&
                    Catch::Contains("float64 data"));
  // Described for what they are: IEEE half is float16, uint16 has no tensor dtype.
  const h5::Handle u16 = h5::open_dataset(f, "/data/u16");
  const auto du = h5::describe(f, u16, "/data/u16");
  CHECK_FALSE(du.dtype.has_value());
  CHECK(du.type_name == "uint16");
  const h5::Handle half = h5::open_dataset(f, "/data/half");
  const auto dh = h5::describe(f, half, "/data/half");
  REQUIRE(dh.dtype.has_value());
  CHECK(*dh.dtype == torch::kFloat16);
  CHECK(torch::equal(h5::read_rows(f, "/data/half", 0, -1, torch::kFloat32), torch::tensor({1.0f, 2.0f})));
  // ... and read as stored: float16 (through float32: HDF5 has no native half memory type).
  const torch::Tensor as_stored = h5::read_rows(f, "/data/half", 0, -1);
  CHECK(as_stored.scalar_type() == torch::kHalf);
  CHECK(torch::equal(as_stored, torch::tensor({1.0f, 2.0f}).to(torch::kHalf)));
  const h5::Handle names = h5::open_dataset(f, "/data/names");
  CHECK(h5::describe(f, names, "/data/names").type_name == "string");
}

TEST_CASE("h5: attributes by kind, with errors naming the object and attribute", "[h5]") {
  const std::string path = cec::test::fresh_path("tmp_io/h5", "attrs.h5");
  {
    h5::File f = h5::create_file(path, true);
    const h5::Handle g = h5::create_group(f, "/episodes/ep_0");
    h5::write_attr(f, g, "length", int64_t{-7});
    h5::write_attr(f, g, "return", 2.25);
    h5::write_attr(f, g, "task", std::string("goal_maze \xce\xbb"));
    h5::write_attr(f, g, "length", int64_t{12});  // rewritten: the last value stays
    h5::close_file(f);
  }
  {
    // Attributes as others write them: fixed-length strings, an array, a 32-bit integer.
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t g = H5Gopen2(f, "/episodes/ep_0", H5P_DEFAULT);
    const hid_t st = H5Tcopy(H5T_C_S1);
    H5Tset_size(st, 8);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(g, "fixed", st, scalar, H5P_DEFAULT, H5P_DEFAULT);
    const char text[8] = {'a', 'b', 'c', 0, 0, 0, 0, 0};
    H5Awrite(a, st, text);
    H5Aclose(a);
    const hsize_t two = 2;
    const hid_t vec = H5Screate_simple(1, &two, nullptr);
    a = H5Acreate2(g, "pair", H5T_NATIVE_INT64, vec, H5P_DEFAULT, H5P_DEFAULT);
    const int64_t vals[2] = {1, 2};
    H5Awrite(a, H5T_NATIVE_INT64, vals);
    H5Aclose(a);
    a = H5Acreate2(g, "i32", H5T_STD_I32BE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    const int32_t i32 = -5;
    H5Awrite(a, H5T_NATIVE_INT32, &i32);
    H5Aclose(a);
    H5Sclose(vec);
    H5Sclose(scalar);
    H5Tclose(st);
    H5Gclose(g);
    H5Fclose(f);
  }
  const h5::File f = h5::open_file(path);
  const std::string obj = "/episodes/ep_0";
  const h5::Handle g = h5::open_group(f, obj);
  CHECK(h5::read_attr_int(f, g, obj, "length") == 12);
  CHECK(h5::read_attr_int(f, g, obj, "i32") == -5);
  CHECK(h5::read_attr_double(f, g, obj, "return") == 2.25);
  CHECK(h5::read_attr_double(f, g, obj, "length") == 12.0);  // numbers accept integers
  CHECK(h5::read_attr_string(f, g, obj, "task") == "goal_maze \xce\xbb");
  CHECK(h5::read_attr_string(f, g, obj, "fixed") == "abc");
  CHECK(h5::attr_kind(g, "length") == h5::AttrKind::kInt);
  CHECK(h5::attr_kind(g, "return") == h5::AttrKind::kFloat);
  CHECK(h5::attr_kind(g, "fixed") == h5::AttrKind::kString);
  CHECK(h5::attr_kind(g, "pair") == h5::AttrKind::kOther);
  CHECK(h5::attr_kind(g, "nope") == h5::AttrKind::kOther);
  CHECK(h5::has_attr(g, "task"));
  CHECK_FALSE(h5::has_attr(g, "nope"));
  CHECK(h5::attr_names(f, g, obj) == std::vector<std::string>{"fixed", "i32", "length", "pair", "return", "task"});
  CHECK(error_of([&] { h5::read_attr_int(f, g, obj, "return"); }) ==
        path + ": /episodes/ep_0 attribute return: expected one integer, found a float with 1 value(s)");
  CHECK(error_of([&] { h5::read_attr_int(f, g, obj, "pair"); }) ==
        path + ": /episodes/ep_0 attribute pair: expected one integer, found an integer with 2 value(s)");
  CHECK(error_of([&] { h5::read_attr_double(f, g, obj, "task"); }) ==
        path + ": /episodes/ep_0 attribute task: expected one number, found a string with 1 value(s)");
  CHECK(error_of([&] { h5::read_attr_string(f, g, obj, "missing"); }) ==
        path + ": /episodes/ep_0 attribute missing: expected a string, found missing");
}

TEST_CASE("h5: string datasets, paths and children", "[h5]") {
  const std::string path = cec::test::fresh_path("tmp_io/h5", "strings.h5");
  {
    h5::File f = h5::create_file(path, false);
    h5::write_fixed_strings(f, "/mask/train", {"demo_0", "demo_10", ""});
    h5::write_fixed_strings(f, "/mask/empty", {});
    h5::write_dataset(f, "/data/demo_1/actions", torch::zeros({2, 7}));
    h5::create_group(f, "/data/demo_0");
    h5::close_file(f);
  }
  {
    // Space-padded fixed strings, as some writers make them, and variable-length ones.
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 6);
    H5Tset_strpad(t, H5T_STR_SPACEPAD);
    const char buf[12] = {'a', 'b', ' ', ' ', ' ', ' ', 'x', 'y', 'z', 'w', 'v', 'u'};
    raw_h5::dataset<char>(f, "/mask/spaced", t, {2}, std::vector<char>(buf, buf + 12));
    H5Tclose(t);
    const hid_t vt = H5Tcopy(H5T_C_S1);
    H5Tset_size(vt, H5T_VARIABLE);
    const char* words[2] = {"first", "second one"};
    const hsize_t two = 2;
    const hid_t space = H5Screate_simple(1, &two, nullptr);
    const hid_t d = H5Dcreate2(f, "/mask/vlen", vt, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, vt, H5S_ALL, H5S_ALL, H5P_DEFAULT, words);
    H5Dclose(d);
    H5Sclose(space);
    H5Tclose(vt);
    H5Fclose(f);
  }
  const h5::File f = h5::open_file(path);
  CHECK(h5::read_strings(f, "/mask/train") == std::vector<std::string>{"demo_0", "demo_10", ""});
  CHECK(h5::read_strings(f, "/mask/empty").empty());
  CHECK(h5::read_strings(f, "/mask/spaced") == std::vector<std::string>{"ab", "xyzwvu"});
  CHECK(h5::read_strings(f, "/mask/vlen") == std::vector<std::string>{"first", "second one"});
  CHECK(h5::children(f, "/data") == std::vector<std::string>{"demo_0", "demo_1"});
  CHECK(h5::children(f, "/") == std::vector<std::string>{"data", "mask"});
  CHECK(h5::exists(f.id, "/data/demo_1/actions"));
  CHECK(h5::exists(f.id, "data/demo_1"));
  CHECK(h5::exists(f.id, "/"));
  CHECK_FALSE(h5::exists(f.id, "/data/demo_2/actions"));
  CHECK_FALSE(h5::exists(f.id, "/data/demo_1/actions/deeper"));
  CHECK(h5::is_group(f.id, "/data/demo_0"));
  CHECK_FALSE(h5::is_group(f.id, "/data/demo_1/actions"));
  CHECK(h5::is_dataset(f.id, "/data/demo_1/actions"));
  CHECK_FALSE(h5::is_dataset(f.id, "/nothing"));
}

TEST_CASE("h5: files that are not readable HDF5 are errors naming the file", "[h5]") {
  const std::string missing = cec::test::fresh_path("tmp_io/h5", "missing.h5");
  CHECK_THAT(error_of([&] { h5::open_file(missing); }), Catch::Contains(missing) && Catch::Contains("no such file"));
  const std::string dir = cec::test::fresh_path("tmp_io/h5", "a_directory.h5");
  fs::create_directories(dir);
  CHECK_THAT(error_of([&] { h5::open_file(dir); }), Catch::Contains("not a regular file"));
  const std::string text = cec::test::fresh_path("tmp_io/h5", "text.h5");
  std::ofstream(text) << "this is not HDF5\n";
  CHECK_THAT(error_of([&] { h5::open_file(text); }),
             Catch::Contains(text) && Catch::Contains("a truncated, corrupt or non-HDF5 file"));
  CHECK_THROWS_AS(h5::open_file(text), cec::InputError);
}

TEST_CASE("h5: a shape beyond what one read may allocate is an error naming the dataset, not an allocation", "[h5]") {
  const std::string path = cec::test::fresh_path("tmp_io/h5", "huge.h5");
  {
    // A chunked dataset declares its extent without storing it: 2^31 x 2^10 float64 = 16 TiB.
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[2] = {hsize_t{1} << 31, hsize_t{1} << 10}, chunk[2] = {1, 1024};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 2, chunk);
    const hid_t d = H5Dcreate2(f, "/huge", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    REQUIRE(d >= 0);
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Fclose(f);
  }
  h5::File f = h5::open_file(path);
  const std::string e = error_of([&] { h5::read_rows(f, "/huge", 0, -1); });
  CHECK_THAT(e, Catch::Contains(path + ": /huge: expected a dataset of at most 16 GiB per read, found dims [2147483648, 1024] of float64"));
  // A slice of it is fine (unwritten chunks read as the fill value, 0).
  CHECK(torch::equal(h5::read_rows(f, "/huge", 5, 7), torch::zeros({2, 1024}, torch::kFloat64)));
}

TEST_CASE("h5: the linked library is thread-safe, as the readers' open requires", "[h5]") {
  hbool_t threadsafe = false;
  REQUIRE(H5is_library_threadsafe(&threadsafe) >= 0);
  CHECK(threadsafe);
  CHECK_NOTHROW(h5::require_threadsafe("some/store"));
}

TEST_CASE("h5: a file written while another thread spawns a child stays openable once closed", "[h5]") {
  // A child process spawned while a file is open for writing inherits its descriptor (HDF5 opens
  // without O_CLOEXEC) and, with HDF5's file locking, its lock: the file could not be opened again
  // until the child exited ("unable to lock file, errno = 11"; seen in the reproduction smoke test
  // when one PPO run drew its curve with gnuplot while the other wrote an episode).
  const std::string path = cec::test::fresh_path("tmp_io/h5", "inherited.h5");
  cec::io::h5::File f = cec::io::h5::create_file(path + ".tmp", true);
  cec::io::h5::write_dataset(f, "/x", torch::arange(6, torch::kFloat32));
  pid_t child = -1;
  char arg0[] = "sleep", arg1[] = "20";
  char* argv[] = {arg0, arg1, nullptr};
  REQUIRE(::posix_spawnp(&child, "sleep", nullptr, nullptr, argv, environ) == 0);
  cec::io::h5::close_file(f);
  fs::rename(path + ".tmp", path);
  std::string error;
  try {
    cec::io::h5::File r = cec::io::h5::open_file(path);
    CHECK(torch::equal(cec::io::h5::read_rows(r, "/x", 0, -1), torch::arange(6, torch::kFloat32)));
  } catch (const std::exception& e) {
    error = e.what();
  }
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  CHECK(error == "");
}
