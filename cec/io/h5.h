// Thin RAII layer over the HDF5 C API shared by the episode store and the RoboMimic files: handles,
// HDF5 failures turned into cec::InputError (HDF5's own stderr stacks silenced), typed attributes
// and row-range dataset reads into tensors.
#pragma once
#include <hdf5.h>
#include <torch/torch.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cec/core/torch_dtype.h"

namespace cec::io::h5 {

// Silences HDF5's automatic error printing (idempotent, thread-safe). Called by every open/create.
void init();
// Fails (cec::Error naming `path`) unless the linked HDF5 library is built thread-safe; asked of the
// library once per process. The readers (EpisodeReader, RoboMimicReader) call it when they open:
// the loader's worker threads read through them at once with no lock of ours around HDF5 (the
// episode store takes none; a RoboMimic file's mutex serialises that file only), so it is the
// thread-safe build's global lock, one for the whole library, that keeps HDF5 consistent. That lock
// also means the workers' HDF5 calls (including decompression) run one at a time.
void require_threadsafe(const std::string& path);
// The messages of the current thread's HDF5 error stack (innermost first), then clears it.
std::string error_text();

// Owns one hid_t and closes it with the matching H5*close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset();
  // Gives up ownership without closing.
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }

 private:
  hid_t id_ = -1;
};

// A file together with its path, so that every error can name both.
struct File {
  Handle id;
  std::string path;
};

// Opens an existing file; an InputError naming the file when it is not a readable HDF5 file.
// The file-access property list of every file the project opens: HDF5's own file locking off
// (h5.cpp says why).
Handle file_access();
File open_file(const std::string& path, bool writable = false);
// Creates (truncates) a file. latest_format: checksummed v1.10 metadata (our own store);
// otherwise the 1.8 format every HDF5 reader understands (RoboMimic files).
File create_file(const std::string& path, bool latest_format);
void flush(const File& f);
// Closes the file, failing with the HDF5 message when anything could not be written.
void close_file(File& f);

bool exists(hid_t loc, const std::string& path);  // every component of a relative/absolute path
bool is_group(hid_t loc, const std::string& path);
bool is_dataset(hid_t loc, const std::string& path);
// Open with errors naming file and key ("a group"/"a dataset", found "missing" or "a dataset"...).
Handle open_group(const File& f, const std::string& path);
Handle open_dataset(const File& f, const std::string& path);
Handle create_group(const File& f, const std::string& path);
std::vector<std::string> children(const File& f, const std::string& group_path);
std::vector<std::string> attr_names(const File& f, hid_t obj, const std::string& obj_path);

// Attributes. Readers accept any integer / float type and fixed or variable-length strings, and
// fail with an InputError naming "<obj_path> attribute <name>" when missing or of another kind.
bool has_attr(hid_t obj, const std::string& name);
int64_t read_attr_int(const File& f, hid_t obj, const std::string& obj_path, const std::string& name);
double read_attr_double(const File& f, hid_t obj, const std::string& obj_path, const std::string& name);
std::string read_attr_string(const File& f, hid_t obj, const std::string& obj_path,
                             const std::string& name);
enum class AttrKind { kInt, kFloat, kString, kOther };
AttrKind attr_kind(hid_t obj, const std::string& name);
void write_attr(const File& f, hid_t obj, const std::string& name, int64_t value);
void write_attr(const File& f, hid_t obj, const std::string& name, double value);
void write_attr(const File& f, hid_t obj, const std::string& name, const std::string& value);

// What a dataset holds: its full dimensions and the tensor dtype it maps to (nullopt when it has
// no numeric equivalent, e.g. strings or compound types); `type_name` describes it for errors.
struct DatasetDesc {
  std::vector<int64_t> dims;
  std::optional<torch::ScalarType> dtype;
  std::string type_name;
  core::ArraySpec per_step() const;  // dims without the leading axis
};
DatasetDesc describe(const File& f, hid_t dset, const std::string& path);

struct WriteOptions {
  int deflate_level = 0;  // > 0: shuffle + deflate (implies chunking)
  bool chunked = false;
  bool fletcher32 = false;  // checksum every chunk (implies chunking)
  int64_t chunk_bytes = 1 << 20;
};
// Writes a contiguous copy of `t` (any supported dtype; bool as h5py's bool enum) at `path`.
void write_dataset(const File& f, const std::string& path, const torch::Tensor& t,
                   const WriteOptions& options = {});
// The most one read_rows call allocates: a larger shape in a file is an input error (a damaged
// header), not an allocation. 16 GiB: above any dataset the framework reads whole.
inline constexpr int64_t kMaxReadBytes = int64_t{16} << 30;
// Rows [begin, end) along the first axis, converted by HDF5 to `as` (default: the stored dtype;
// IEEE half is read through float32).
torch::Tensor read_rows(const File& f, const std::string& path, int64_t begin, int64_t end,
                        std::optional<torch::ScalarType> as = std::nullopt);
// A 1-D dataset of fixed- or variable-length strings.
std::vector<std::string> read_strings(const File& f, const std::string& path);
void write_fixed_strings(const File& f, const std::string& path, const std::vector<std::string>& s);

// Memory type for a tensor dtype (bool: 1-byte enum FALSE=0/TRUE=1, as h5py writes it).
Handle memory_type(torch::ScalarType dtype);

}  // namespace cec::io::h5
