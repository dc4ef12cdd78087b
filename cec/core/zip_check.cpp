#include "cec/core/zip_check.h"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "cec/core/error.h"
#include "cec/core/fs.h"

namespace cec::core {

namespace {

constexpr uint32_t kEocd = 0x06054b50, kZip64Locator = 0x07064b50, kZip64Eocd = 0x06064b50;
constexpr uint32_t kCentral = 0x02014b50, kLocal = 0x04034b50;
// A deflated entry of LibTorch's archives is TorchScript source or debug info: far below this.
constexpr uint64_t kMaxInflated = uint64_t{1} << 30;

struct Reader {
  const std::string& bytes;
  const std::string& path;
  const std::string& what;

  [[noreturn]] void bad(const std::string& key, const std::string& expected, const std::string& found) const {
    fail_input(path, key, expected + " (" + what + ")", found);
  }
  // Little-endian unsigned of n bytes at offset; out of the file is an error.
  uint64_t le(uint64_t offset, int n, const std::string& key) const {
    if (offset > bytes.size() || bytes.size() - offset < static_cast<uint64_t>(n))
      bad(key, "a field inside the file's " + std::to_string(bytes.size()) + " bytes",
          "offset " + std::to_string(offset) + " + " + std::to_string(n));
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(bytes[offset + static_cast<uint64_t>(i)]);
    return v;
  }
};

uint32_t crc_of(const char* data, uint64_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (n > 0) {
    const uInt chunk = static_cast<uInt>(std::min<uint64_t>(n, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk;
    n -= chunk;
  }
  return static_cast<uint32_t>(crc);
}

// Inflates a raw deflate stream of exactly `usize` bytes; false when it is not one.
bool inflate_exact(const char* data, uint64_t csize, uint64_t usize, std::vector<char>& out) {
  out.assign(usize, 0);
  z_stream s{};
  if (inflateInit2(&s, -MAX_WBITS) != Z_OK) return false;
  s.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data));
  s.avail_in = static_cast<uInt>(csize);
  s.next_out = reinterpret_cast<Bytef*>(out.data());
  s.avail_out = static_cast<uInt>(usize);
  const int rc = inflate(&s, Z_FINISH);
  const bool ok = rc == Z_STREAM_END && s.total_out == usize;
  inflateEnd(&s);
  return ok;
}

}  // namespace

void verify_zip_bytes(const std::string& bytes, const std::string& path, const std::string& what) {
  const Reader r{bytes, path, what};
  const uint64_t size = bytes.size();
  if (size < 22) r.bad("", "a zip archive", std::to_string(size) + " bytes");
  // The end-of-central-directory record: the last "PK\5\6" with room for its 22 bytes.
  uint64_t eocd = size;
  for (uint64_t p = size - 22, stop = size > 22 + 65535 ? size - 22 - 65535 : 0;; --p) {
    if (r.le(p, 4, "zip end record") == kEocd) {
      eocd = p;
      break;
    }
    if (p == stop) break;
  }
  if (eocd == size) r.bad("", "a zip archive (its end record)", "none: the file is truncated or not an archive");
  uint64_t entries = r.le(eocd + 10, 2, "zip end record");
  uint64_t cd_size = r.le(eocd + 12, 4, "zip end record");
  uint64_t cd_offset = r.le(eocd + 16, 4, "zip end record");
  // LibTorch writes zip64 end records too, and its reader (miniz) takes them when present: read
  // both, and refuse an archive whose two records disagree.
  const bool saturated = entries == 0xFFFF || cd_size == 0xFFFFFFFF || cd_offset == 0xFFFFFFFF;
  const bool has_zip64 = eocd >= 20 && r.le(eocd - 20, 4, "zip64 locator") == kZip64Locator;
  if (saturated && !has_zip64) r.bad("zip64 locator", "the zip64 locator before the end record", "none");
  if (has_zip64) {
    const uint64_t z64 = r.le(eocd - 20 + 8, 8, "zip64 locator");
    if (r.le(z64, 4, "zip64 end record") != kZip64Eocd)
      r.bad("zip64 end record", "its signature at offset " + std::to_string(z64), "other bytes");
    const uint64_t e64 = r.le(z64 + 32, 8, "zip64 end record"), s64 = r.le(z64 + 40, 8, "zip64 end record"),
                   o64 = r.le(z64 + 48, 8, "zip64 end record");
    if ((entries != 0xFFFF && entries != e64) || (cd_size != 0xFFFFFFFF && cd_size != s64) ||
        (cd_offset != 0xFFFFFFFF && cd_offset != o64))
      r.bad("zip end records", "the same central directory in the end record and the zip64 end record",
            "entries " + std::to_string(entries) + " / " + std::to_string(e64) + ", size " + std::to_string(cd_size) +
                " / " + std::to_string(s64) + ", offset " + std::to_string(cd_offset) + " / " + std::to_string(o64));
    entries = e64;
    cd_size = s64;
    cd_offset = o64;
  }
  if (cd_offset > eocd || cd_size > eocd - cd_offset)
    r.bad("zip central directory", "inside the file before its end record",
          "offset " + std::to_string(cd_offset) + " size " + std::to_string(cd_size));
  if (entries == 0 || entries > cd_size / 46)
    r.bad("zip central directory", "1 to " + std::to_string(cd_size / 46) + " entries in its " +
                                       std::to_string(cd_size) + " bytes", std::to_string(entries));
  uint64_t at = cd_offset;
  std::vector<char> inflated;
  for (uint64_t i = 0; i < entries; ++i) {
    const std::string key = "zip entry " + std::to_string(i);
    if (at + 46 > cd_offset + cd_size || r.le(at, 4, key) != kCentral)
      r.bad(key, "a central directory header", "other bytes at offset " + std::to_string(at));
    const uint64_t method = r.le(at + 10, 2, key);
    const uint32_t crc = static_cast<uint32_t>(r.le(at + 16, 4, key));
    uint64_t csize = r.le(at + 20, 4, key), usize = r.le(at + 24, 4, key);
    const uint64_t nlen = r.le(at + 28, 2, key), elen = r.le(at + 30, 2, key), clen = r.le(at + 32, 2, key);
    if (r.le(at + 34, 2, key) != 0) r.bad(key, "an entry on disk 0 (a single-file archive)", "another disk number");
    const uint64_t external = r.le(at + 38, 4, key);
    uint64_t local = r.le(at + 42, 4, key);
    if (at + 46 + nlen + elen + clen > cd_offset + cd_size)
      r.bad(key, "a header inside the central directory", "one running past it");
    const std::string name = bytes.substr(at + 46, nlen);
    const std::string ekey = "zip entry '" + name + "'";
    // miniz (LibTorch's reader) takes the DOS directory attribute for a folder and reads nothing.
    if ((external & 0x10) != 0 || (!name.empty() && name.back() == '/'))
      r.bad(ekey, "a file entry", "a directory entry (attributes " + std::to_string(external) + ")");
    // Zip64 extended information: the 8-byte values of the fields saturated above, in order.
    for (uint64_t e = at + 46 + nlen, end = e + elen; e + 4 <= end;) {
      const uint64_t id = r.le(e, 2, ekey), len = r.le(e + 2, 2, ekey);
      if (e + 4 + len > end) r.bad(ekey, "extra fields inside the header", "one running past it");
      if (id == 0x0001) {
        uint64_t f = e + 4;
        auto take = [&](uint64_t& v) {
          if (v != 0xFFFFFFFF) return;
          if (f + 8 > e + 4 + len) r.bad(ekey, "the zip64 sizes its header announces", "a short zip64 field");
          v = r.le(f, 8, ekey);
          f += 8;
        };
        take(usize);
        take(csize);
        take(local);
      }
      e += 4 + len;
    }
    if (r.le(local, 4, ekey) != kLocal)
      r.bad(ekey, "a local header at offset " + std::to_string(local), "other bytes");
    const uint64_t local_nlen = r.le(local + 26, 2, ekey);
    const uint64_t data = local + 30 + local_nlen + r.le(local + 28, 2, ekey);
    if (local_nlen != nlen || bytes.compare(local + 30, nlen, name) != 0)
      r.bad(ekey, "a local header of the same name", "another name at offset " + std::to_string(local));
    if (data > cd_offset || csize > cd_offset - data)
      r.bad(ekey, "data inside the file before the central directory",
            "offset " + std::to_string(data) + " size " + std::to_string(csize));
    uint32_t actual = 0;
    if (method == 0) {
      if (csize != usize) r.bad(ekey, "equal sizes for a stored entry", std::to_string(csize) + " vs " + std::to_string(usize));
      actual = crc_of(bytes.data() + data, csize);
    } else if (method == 8) {
      if (usize > kMaxInflated || csize > 0xFFFFFFFFu)
        r.bad(ekey, "a deflated entry of at most 1 GiB", std::to_string(usize) + " bytes");
      if (!inflate_exact(bytes.data() + data, csize, usize, inflated))
        r.bad(ekey, "a deflate stream of " + std::to_string(usize) + " bytes", "a damaged stream");
      actual = crc_of(inflated.data(), usize);
    } else {
      r.bad(ekey, "a stored or deflated entry", "compression method " + std::to_string(method));
    }
    if (actual != crc) {
      char found[64];
      std::snprintf(found, sizeof found, "CRC-32 %08x over its bytes, %08x recorded", actual, crc);
      r.bad(ekey, "intact data", std::string(found) + ": the file is damaged");
    }
    at += 46 + nlen + elen + clen;
  }
}

std::string read_verified_archive(const std::string& path, const std::string& what) {
  std::string bytes = read_text(path);
  verify_zip_bytes(bytes, path, what);
  return bytes;
}

torch::serialize::InputArchive load_verified_archive(const std::string& path, const std::string& what,
                                                     torch::Device device) {
  return load_archive_bytes(read_verified_archive(path, what), path, what, device);
}

torch::serialize::InputArchive load_archive_bytes(const std::string& bytes, const std::string& path,
                                                  const std::string& what, torch::Device device) {
  torch::serialize::InputArchive ar;
  try {
    ar.load_from(bytes.data(), bytes.size(), device);
  } catch (const std::exception& e) {
    fail_input(path, "", what, std::string("an unreadable file (") + e.what() + ")");
  }
  return ar;
}

}  // namespace cec::core
