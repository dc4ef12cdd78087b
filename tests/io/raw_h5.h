// Test-only helpers on the bare HDF5 C API: write "foreign" files (as robomimic/h5py would) and
// inspect files the project wrote, without going through cec/io code.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace raw_h5 {

inline hid_t lcpl() {
  hid_t p = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(p, 1);
  return p;
}

template <class T>
inline void dataset(hid_t file, const std::string& path, hid_t type, const std::vector<hsize_t>& dims,
                    const std::vector<T>& values) {
  hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t l = lcpl();
  hid_t d = H5Dcreate2(file, path.c_str(), type, space, l, H5P_DEFAULT, H5P_DEFAULT);
  if (!values.empty()) H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(d);
  H5Pclose(l);
  H5Sclose(space);
}

inline void attr_int(hid_t obj, const std::string& name, int64_t v) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT64, &v);
  H5Aclose(a);
  H5Sclose(space);
}

inline void attr_vlen_string(hid_t obj, const std::string& name, const std::string& v) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* p = v.c_str();
  H5Awrite(a, t, &p);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(t);
}

inline void fixed_strings(hid_t file, const std::string& path, const std::vector<std::string>& s, size_t width) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, width);
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  std::vector<char> buf(width * s.size(), '\0');
  for (size_t i = 0; i < s.size(); ++i) std::memcpy(buf.data() + i * width, s[i].data(), s[i].size());
  hsize_t dims[1] = {s.size()};
  hid_t space = H5Screate_simple(1, dims, nullptr);
  hid_t l = lcpl();
  hid_t d = H5Dcreate2(file, path.c_str(), t, space, l, H5P_DEFAULT, H5P_DEFAULT);
  if (!s.empty()) H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
  H5Dclose(d);
  H5Pclose(l);
  H5Sclose(space);
  H5Tclose(t);
}

inline std::vector<std::string> links(hid_t file, const std::string& group) {
  std::vector<std::string> out;
  hid_t g = H5Gopen2(file, group.c_str(), H5P_DEFAULT);
  H5G_info_t info{};
  H5Gget_info(g, &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[256] = {0};
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
    out.push_back(name);
  }
  H5Gclose(g);
  return out;
}

inline std::vector<std::string> attrs(hid_t obj) {
  std::vector<std::string> out;
  hsize_t idx = 0;
  H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx,
              [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
                static_cast<std::vector<std::string>*>(data)->push_back(name);
                return 0;
              },
              &out);
  return out;
}

inline std::vector<hsize_t> dims(hid_t file, const std::string& path) {
  hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  hid_t s = H5Dget_space(d);
  std::vector<hsize_t> out(static_cast<size_t>(H5Sget_simple_extent_ndims(s)));
  H5Sget_simple_extent_dims(s, out.data(), nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return out;
}

// Class and byte size of a dataset's element type.
inline std::pair<H5T_class_t, size_t> type_of(hid_t file, const std::string& path) {
  hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  hid_t t = H5Dget_type(d);
  auto out = std::make_pair(H5Tget_class(t), H5Tget_size(t));
  H5Tclose(t);
  H5Dclose(d);
  return out;
}

}  // namespace raw_h5
