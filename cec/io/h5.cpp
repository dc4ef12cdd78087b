// RAII layer over the HDF5 C API with errors that name the file and the HDF5 path.
#include "cec/io/h5.h"

#include <sys/stat.h>

#include <cstring>
#include <mutex>

#include "cec/core/error.h"

namespace cec::io::h5 {

void init() {
  static std::once_flag once;
  std::call_once(once, [] {
    H5open();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  });
  // The automatic printing setting is per thread in a thread-safe HDF5 build.
  thread_local bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    silenced = true;
  }
}

void require_threadsafe(const std::string& path) {
  static const bool threadsafe = [] {
    hbool_t ts = false;
    return H5is_library_threadsafe(&ts) >= 0 && ts;
  }();
  if (!threadsafe) {
    unsigned major = 0, minor = 0, release = 0;
    H5get_libversion(&major, &minor, &release);
    throw Error(path + ": the HDF5 library (" + std::to_string(major) + "." + std::to_string(minor) + "." +
                std::to_string(release) +
                ") is not built thread-safe, and the readers are used from several threads without a lock "
                "of their own: link an HDF5 built with --enable-threadsafe (Debian's libhdf5 is)");
  }
}

std::string error_text() {
  std::vector<std::string> messages;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned, const H5E_error2_t* err, void* data) -> herr_t {
        auto* out = static_cast<std::vector<std::string>*>(data);
        if (err->desc && *err->desc && out->size() < 2) out->push_back(err->desc);
        return 0;
      },
      &messages);
  H5Eclear2(H5E_DEFAULT);
  std::string text;
  for (const auto& m : messages) text += (text.empty() ? "" : "; ") + m;
  return text.empty() ? "HDF5 error" : text;
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: H5Idec_ref(id_); break;
  }
  id_ = -1;
}

namespace {

[[noreturn]] void fail_h5(const std::string& file, const std::string& key, const std::string& expected) {
  fail_input(file, key, expected, "an HDF5 failure (" + error_text() + ")");
}

Handle checked(hid_t id, const std::string& file, const std::string& key, const std::string& expected) {
  if (id < 0) fail_h5(file, key, expected);
  return Handle(id);
}

std::string join(const std::string& parent, const std::string& name) {
  if (parent.empty() || parent == "/") return "/" + name;
  return parent + "/" + name;
}

int object_type(hid_t loc, const std::string& path) {
  if (!exists(loc, path)) return H5I_BADID;
  Handle obj(H5Oopen(loc, path.c_str(), H5P_DEFAULT));
  if (!obj.valid()) {
    H5Eclear2(H5E_DEFAULT);
    return H5I_BADID;
  }
  return H5Iget_type(obj);
}

std::string kind_of(hid_t loc, const std::string& path) {
  switch (object_type(loc, path)) {
    case H5I_GROUP: return "a group";
    case H5I_DATASET: return "a dataset";
    case H5I_BADID: return "missing";
    default: return "another kind of object";
  }
}

}  // namespace

// File access without HDF5's own per-file flock (HDF5 >= 1.10 takes one on every open). The
// project's files are written to PATH.tmp and renamed into place, readers open committed files
// only, and the episode store has its own writer lock; HDF5's lock added nothing but a failure: a
// child process (gnuplot, spawned by another thread) inherits the descriptor of a file being
// written together with its lock, and the file cannot be opened again until the child exits
// ("unable to lock file, errno = 11").
Handle file_access() {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_file_locking(fapl, false, true);
  return fapl;
}

File open_file(const std::string& path, bool writable) {
  init();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail_input(path, "", "an HDF5 file", "no such file");
  if (!S_ISREG(st.st_mode)) fail_input(path, "", "an HDF5 file", "not a regular file");
  const Handle fapl = file_access();
  const hid_t id = H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl);
  if (id < 0) {
    fail_input(path, "/", "a readable HDF5 file",
               "a truncated, corrupt or non-HDF5 file (" + error_text() + ")");
  }
  return File{Handle(id), path};
}

File create_file(const std::string& path, bool latest_format) {
  init();
  Handle fapl = file_access();
  if (latest_format) {
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110);
  } else {
    H5Pset_libver_bounds(fapl, H5F_LIBVER_EARLIEST, H5F_LIBVER_V18);
  }
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  if (id < 0) throw Error(path + ": cannot create HDF5 file (" + error_text() + ")");
  return File{Handle(id), path};
}

void flush(const File& f) {
  if (H5Fflush(f.id, H5F_SCOPE_GLOBAL) < 0) throw Error(f.path + ": flush failed (" + error_text() + ")");
}

void close_file(File& f) {
  if (!f.id.valid()) return;
  // Closed explicitly (not by the Handle) so that a failed final flush is reported.
  if (H5Fclose(f.id.release()) < 0) throw Error(f.path + ": close failed (" + error_text() + ")");
}

bool exists(hid_t loc, const std::string& path) {
  if (path.empty() || path == "/") return true;
  std::string prefix = path[0] == '/' ? "" : ".";
  size_t pos = path[0] == '/' ? 1 : 0;
  while (pos <= path.size()) {
    size_t next = path.find('/', pos);
    if (next == std::string::npos) next = path.size();
    const std::string part = path.substr(pos, next - pos);
    if (!part.empty()) {
      prefix = (prefix == "." ? part : prefix + "/" + part);
      const htri_t e = H5Lexists(loc, prefix.c_str(), H5P_DEFAULT);
      if (e <= 0) {
        H5Eclear2(H5E_DEFAULT);
        return false;
      }
    }
    pos = next + 1;
  }
  return true;
}

bool is_group(hid_t loc, const std::string& path) { return object_type(loc, path) == H5I_GROUP; }
bool is_dataset(hid_t loc, const std::string& path) { return object_type(loc, path) == H5I_DATASET; }

Handle open_group(const File& f, const std::string& path) {
  if (!is_group(f.id, path)) fail_input(f.path, path, "a group", kind_of(f.id, path));
  return checked(H5Gopen2(f.id, path.c_str(), H5P_DEFAULT), f.path, path, "a readable group");
}

Handle open_dataset(const File& f, const std::string& path) {
  if (!is_dataset(f.id, path)) fail_input(f.path, path, "a dataset", kind_of(f.id, path));
  return checked(H5Dopen2(f.id, path.c_str(), H5P_DEFAULT), f.path, path, "a readable dataset");
}

Handle create_group(const File& f, const std::string& path) {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl, 1);
  // Attributes stay in the object header (compact) rather than dense storage: HDF5 1.10's H5Ocopy
  // crashes copying variable-length string attributes held in dense storage.
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_attr_phase_change(gcpl, 256, 200);
  const hid_t id = H5Gcreate2(f.id, path.c_str(), lcpl, gcpl, H5P_DEFAULT);
  if (id < 0) throw Error(f.path + ": " + path + ": cannot create group (" + error_text() + ")");
  return Handle(id);
}

std::vector<std::string> children(const File& f, const std::string& group_path) {
  Handle g = open_group(f, group_path);
  H5G_info_t info{};
  if (H5Gget_info(g, &info) < 0) fail_h5(f.path, group_path, "a readable group");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t n = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (n < 0) fail_h5(f.path, group_path, "readable links");
    std::string name(static_cast<size_t>(n), '\0');
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

std::vector<std::string> attr_names(const File& f, hid_t obj, const std::string& obj_path) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  const herr_t rc = H5Aiterate2(
      obj, H5_INDEX_NAME, H5_ITER_INC, &idx,
      [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &names);
  if (rc < 0) fail_h5(f.path, obj_path, "readable attributes");
  return names;
}

bool has_attr(hid_t obj, const std::string& name) {
  const htri_t e = H5Aexists(obj, name.c_str());
  if (e < 0) H5Eclear2(H5E_DEFAULT);
  return e > 0;
}

namespace {

struct OpenAttr {
  Handle attr, type;
  H5T_class_t cls = H5T_NO_CLASS;
  hssize_t points = 0;
};

OpenAttr open_attr(const File& f, hid_t obj, const std::string& obj_path, const std::string& name,
                   const std::string& expected) {
  const std::string key = obj_path + " attribute " + name;
  if (!has_attr(obj, name)) fail_input(f.path, key, expected, "missing");
  OpenAttr a;
  a.attr = checked(H5Aopen(obj, name.c_str(), H5P_DEFAULT), f.path, key, expected);
  a.type = checked(H5Aget_type(a.attr), f.path, key, expected);
  a.cls = H5Tget_class(a.type);
  Handle space = checked(H5Aget_space(a.attr), f.path, key, expected);
  a.points = H5Sget_simple_extent_npoints(space);
  return a;
}

std::string class_name(H5T_class_t cls) {
  switch (cls) {
    case H5T_INTEGER: return "an integer";
    case H5T_FLOAT: return "a float";
    case H5T_STRING: return "a string";
    case H5T_ENUM: return "an enum";
    case H5T_COMPOUND: return "a compound";
    default: return "another type";
  }
}

}  // namespace

AttrKind attr_kind(hid_t obj, const std::string& name) {
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  if (!attr.valid()) {
    H5Eclear2(H5E_DEFAULT);
    return AttrKind::kOther;
  }
  Handle type(H5Aget_type(attr));
  Handle space(H5Aget_space(attr));
  if (H5Sget_simple_extent_npoints(space) != 1) return AttrKind::kOther;
  switch (H5Tget_class(type)) {
    case H5T_INTEGER: return AttrKind::kInt;
    case H5T_FLOAT: return AttrKind::kFloat;
    case H5T_STRING: return AttrKind::kString;
    default: return AttrKind::kOther;
  }
}

int64_t read_attr_int(const File& f, hid_t obj, const std::string& obj_path, const std::string& name) {
  const std::string expected = "one integer";
  OpenAttr a = open_attr(f, obj, obj_path, name, expected);
  const std::string key = obj_path + " attribute " + name;
  if (a.cls != H5T_INTEGER || a.points != 1) {
    fail_input(f.path, key, expected, class_name(a.cls) + " with " + std::to_string(a.points) + " value(s)");
  }
  int64_t v = 0;
  if (H5Aread(a.attr, H5T_NATIVE_INT64, &v) < 0) fail_h5(f.path, key, expected);
  return v;
}

double read_attr_double(const File& f, hid_t obj, const std::string& obj_path, const std::string& name) {
  const std::string expected = "one number";
  OpenAttr a = open_attr(f, obj, obj_path, name, expected);
  const std::string key = obj_path + " attribute " + name;
  if ((a.cls != H5T_INTEGER && a.cls != H5T_FLOAT) || a.points != 1) {
    fail_input(f.path, key, expected, class_name(a.cls) + " with " + std::to_string(a.points) + " value(s)");
  }
  double v = 0;
  if (H5Aread(a.attr, H5T_NATIVE_DOUBLE, &v) < 0) fail_h5(f.path, key, expected);
  return v;
}

std::string read_attr_string(const File& f, hid_t obj, const std::string& obj_path,
                             const std::string& name) {
  const std::string expected = "a string";
  OpenAttr a = open_attr(f, obj, obj_path, name, expected);
  const std::string key = obj_path + " attribute " + name;
  if (a.cls != H5T_STRING || a.points != 1) {
    fail_input(f.path, key, expected, class_name(a.cls) + " with " + std::to_string(a.points) + " value(s)");
  }
  if (H5Tis_variable_str(a.type) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5Tget_cset(a.type));
    char* p = nullptr;
    if (H5Aread(a.attr, mem, &p) < 0) fail_h5(f.path, key, expected);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const size_t n = H5Tget_size(a.type);
  if (n > (size_t{64} << 20))  // a width from the file: capped before allocating
    fail_input(f.path, key, "a string of at most 64 MiB", std::to_string(n) + " bytes");
  std::string s(n, '\0');
  if (H5Aread(a.attr, a.type, s.data()) < 0) fail_h5(f.path, key, expected);
  const size_t end = s.find('\0');
  if (end != std::string::npos) s.resize(end);
  return s;
}

namespace {

void write_attr_raw(const File& f, hid_t obj, const std::string& name, hid_t type, const void* data) {
  if (has_attr(obj, name)) H5Adelete(obj, name.c_str());
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid() || H5Awrite(attr, type, data) < 0) {
    throw Error(f.path + ": attribute " + name + ": write failed (" + error_text() + ")");
  }
}

}  // namespace

void write_attr(const File& f, hid_t obj, const std::string& name, int64_t value) {
  write_attr_raw(f, obj, name, H5T_NATIVE_INT64, &value);
}

void write_attr(const File& f, hid_t obj, const std::string& name, double value) {
  write_attr_raw(f, obj, name, H5T_NATIVE_DOUBLE, &value);
}

void write_attr(const File& f, hid_t obj, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const char* p = value.c_str();
  write_attr_raw(f, obj, name, type, &p);
}

Handle memory_type(torch::ScalarType dtype) {
  switch (dtype) {
    case torch::kUInt8: return Handle(H5Tcopy(H5T_NATIVE_UINT8));
    case torch::kInt8: return Handle(H5Tcopy(H5T_NATIVE_INT8));
    case torch::kInt16: return Handle(H5Tcopy(H5T_NATIVE_INT16));
    case torch::kInt32: return Handle(H5Tcopy(H5T_NATIVE_INT32));
    case torch::kInt64: return Handle(H5Tcopy(H5T_NATIVE_INT64));
    case torch::kFloat32: return Handle(H5Tcopy(H5T_NATIVE_FLOAT));
    case torch::kFloat64: return Handle(H5Tcopy(H5T_NATIVE_DOUBLE));
    case torch::kBool: {
      Handle t(H5Tenum_create(H5T_NATIVE_INT8));
      int8_t v = 0;
      H5Tenum_insert(t, "FALSE", &v);
      v = 1;
      H5Tenum_insert(t, "TRUE", &v);
      return t;
    }
    default: throw Error(std::string("HDF5: unsupported tensor dtype ") + c10::toString(dtype));
  }
}

core::ArraySpec DatasetDesc::per_step() const {
  core::ArraySpec s;
  s.dtype = core::from_torch(dtype.value_or(torch::kFloat32)).value_or(core::DType::kFloat32);
  if (!dims.empty()) s.shape.assign(dims.begin() + 1, dims.end());
  return s;
}

DatasetDesc describe(const File& f, hid_t dset, const std::string& path) {
  DatasetDesc d;
  Handle space = checked(H5Dget_space(dset), f.path, path, "a readable dataset");
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) fail_h5(f.path, path, "a simple dataspace");
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  d.dims.assign(dims.begin(), dims.end());
  Handle type = checked(H5Dget_type(dset), f.path, path, "a readable dataset");
  const H5T_class_t cls = H5Tget_class(type);
  const size_t size = H5Tget_size(type);
  if (cls == H5T_INTEGER) {
    const bool sign = H5Tget_sign(type) == H5T_SGN_2;
    if (sign && size == 1) d.dtype = torch::kInt8;
    if (sign && size == 2) d.dtype = torch::kInt16;
    if (sign && size == 4) d.dtype = torch::kInt32;
    if (sign && size == 8) d.dtype = torch::kInt64;
    if (!sign && size == 1) d.dtype = torch::kUInt8;
    d.type_name = d.dtype ? core::dtype_name(*d.dtype) : std::string(sign ? "int" : "uint") + std::to_string(8 * size);
  } else if (cls == H5T_FLOAT) {
    if (size == 2) d.dtype = torch::kFloat16;
    if (size == 4) d.dtype = torch::kFloat32;
    if (size == 8) d.dtype = torch::kFloat64;
    d.type_name = d.dtype ? core::dtype_name(*d.dtype) : "float" + std::to_string(8 * size);
  } else if (cls == H5T_ENUM && size == 1 && H5Tget_nmembers(type) == 2) {
    d.dtype = torch::kBool;
    d.type_name = "bool";
  } else if (cls == H5T_STRING) {
    d.type_name = "string";
  } else {
    d.type_name = class_name(cls).substr(class_name(cls).find(' ') + 1);
  }
  return d;
}

void write_dataset(const File& f, const std::string& path, const torch::Tensor& t_in,
                   const WriteOptions& options) {
  const torch::Tensor t = t_in.contiguous().cpu();
  std::vector<hsize_t> dims(t.sizes().begin(), t.sizes().end());
  Handle space(dims.empty() ? H5Screate(H5S_SCALAR)
                            : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  Handle type = memory_type(t.scalar_type());
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  const bool chunked = (options.chunked || options.deflate_level > 0 || options.fletcher32) &&
                       !dims.empty() && t.numel() > 0;
  if (chunked) {
    std::vector<hsize_t> chunk = dims;
    const int64_t row_bytes = std::max<int64_t>(1, t.numel() / t.size(0) * t.element_size());
    chunk[0] = static_cast<hsize_t>(std::clamp<int64_t>(options.chunk_bytes / row_bytes, 1, t.size(0)));
    H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
    if (options.deflate_level > 0) {
      H5Pset_shuffle(dcpl);
      H5Pset_deflate(dcpl, static_cast<unsigned>(options.deflate_level));
    }
    if (options.fletcher32) H5Pset_fletcher32(dcpl);
  }
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl, 1);
  Handle dset(H5Dcreate2(f.id, path.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT));
  if (!dset.valid() || (t.numel() > 0 && H5Dwrite(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data_ptr()) < 0)) {
    throw Error(f.path + ": " + path + ": dataset write failed (" + error_text() + ")");
  }
}

torch::Tensor read_rows(const File& f, const std::string& path, int64_t begin, int64_t end,
                        std::optional<torch::ScalarType> as) {
  Handle dset = open_dataset(f, path);
  const DatasetDesc d = describe(f, dset, path);
  if (d.dims.empty()) fail_input(f.path, path, "an array with a time axis", "a scalar dataset");
  if (!d.dtype) fail_input(f.path, path, "a numeric dataset", d.type_name);
  const int64_t rows = d.dims[0];
  if (end < 0) end = rows;
  check(begin >= 0 && begin <= end && end <= rows,
        f.path + ": " + path + ": rows [" + std::to_string(begin) + ", " + std::to_string(end) +
            ") outside [0, " + std::to_string(rows) + ")");
  std::vector<int64_t> out_shape = d.dims;
  out_shape[0] = end - begin;
  const torch::ScalarType dtype = as.value_or(*d.dtype);
  // IEEE half has no native HDF5 memory type: HDF5 converts it to float32, torch to half.
  if (dtype == torch::kHalf) return read_rows(f, path, begin, end, torch::kFloat32).to(torch::kHalf);
  // The shape comes from the file: a damaged header must not become an absurd allocation.
  const int64_t element = static_cast<int64_t>(c10::elementSize(dtype));
  int64_t bytes = element;
  for (int64_t n : out_shape) {
    if (n < 0 || (n > 0 && bytes > kMaxReadBytes / n))
      fail_input(f.path, path, "a dataset of at most " + std::to_string(kMaxReadBytes >> 30) + " GiB per read",
                 "dims " + c10::str(torch::IntArrayRef(d.dims)) + " of " + core::dtype_name(dtype));
    bytes *= n;
  }
  torch::Tensor out = torch::empty(out_shape, torch::TensorOptions().dtype(dtype));
  if (out.numel() == 0) return out;
  Handle fspace(H5Dget_space(dset));
  std::vector<hsize_t> start(d.dims.size(), 0), count(d.dims.begin(), d.dims.end());
  start[0] = static_cast<hsize_t>(begin);
  count[0] = static_cast<hsize_t>(end - begin);
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
  Handle mtype = memory_type(dtype);
  if (H5Dread(dset, mtype, mspace, fspace, H5P_DEFAULT, out.data_ptr()) < 0) {
    fail_input(f.path, path, std::string("readable ") + core::dtype_name(dtype) + " data",
               "a read failure, the file is damaged (" + error_text() + ")");
  }
  return out;
}

std::vector<std::string> read_strings(const File& f, const std::string& path) {
  Handle dset = open_dataset(f, path);
  Handle type(H5Dget_type(dset));
  if (H5Tget_class(type) != H5T_STRING) {
    fail_input(f.path, path, "an array of byte strings", describe(f, dset, path).type_name + " data");
  }
  Handle space(H5Dget_space(dset));
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<std::string> out;
  if (n <= 0) return out;
  if (static_cast<uint64_t>(n) > static_cast<uint64_t>(kMaxReadBytes) / sizeof(char*))
    fail_input(f.path, path, "at most " + std::to_string(kMaxReadBytes / static_cast<int64_t>(sizeof(char*))) + " strings",
               std::to_string(n));
  if (H5Tis_variable_str(type) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem, H5T_VARIABLE);
    std::vector<char*> ptrs(static_cast<size_t>(n), nullptr);
    if (H5Dread(dset, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0) {
      fail_input(f.path, path, "readable strings", "a read failure (" + error_text() + ")");
    }
    for (char* p : ptrs) out.emplace_back(p ? p : "");
    H5Dvlen_reclaim(mem, space, H5P_DEFAULT, ptrs.data());
    return out;
  }
  const size_t size = H5Tget_size(type);
  // Count and width come from the file: capped before allocating (found by fuzz_robomimic).
  if (size == 0 || static_cast<uint64_t>(n) > static_cast<uint64_t>(kMaxReadBytes) / size)
    fail_input(f.path, path, "strings of at most " + std::to_string(kMaxReadBytes >> 30) + " GiB in all",
               std::to_string(n) + " strings of " + std::to_string(size) + " bytes");
  std::vector<char> buf(size * static_cast<size_t>(n));
  if (H5Dread(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) {
    fail_input(f.path, path, "readable strings", "a read failure (" + error_text() + ")");
  }
  for (hssize_t i = 0; i < n; ++i) {
    std::string s(buf.data() + static_cast<size_t>(i) * size, size);
    const size_t end = s.find('\0');
    if (end != std::string::npos) s.resize(end);
    while (!s.empty() && s.back() == ' ') s.pop_back();
    out.push_back(s);
  }
  return out;
}

void write_fixed_strings(const File& f, const std::string& path, const std::vector<std::string>& s) {
  size_t width = 1;
  for (const auto& x : s) width = std::max(width, x.size());
  std::vector<char> buf(width * s.size(), '\0');
  for (size_t i = 0; i < s.size(); ++i) std::memcpy(buf.data() + i * width, s[i].data(), s[i].size());
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type, width);
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  const hsize_t dims[1] = {s.size()};
  Handle space(H5Screate_simple(1, dims, nullptr));
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl, 1);
  Handle dset(H5Dcreate2(f.id, path.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT));
  if (!dset.valid() || (!s.empty() && H5Dwrite(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)) {
    throw Error(f.path + ": " + path + ": string dataset write failed (" + error_text() + ")");
  }
}

}  // namespace cec::io::h5
