// core::read_verified_archive: a hand-made zip (fields and CRC-32 written by
// hand), LibTorch's own archives (zip64, stored tensors, deflated TorchScript
// code), and damage of each kind.
#include <catch2/catch.hpp>
#include <torch/script.h>
#include <torch/torch.h>

#include <sstream>
#include <string>

#include "cec/core/error.h"
#include "cec/core/zip_check.h"

using cec::core::verify_zip_bytes;

namespace {

void put(std::string &s, uint64_t v, int n) {
  for (int i = 0; i < n; ++i)
    s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

// One stored entry "a.txt" holding "123456789", whose CRC-32 is the standard
// check value 0xCBF43926 (the CRC-32/ISO-HDLC catalogue's), unless `crc` says
// otherwise.
std::string hand_zip(uint32_t crc = 0xCBF43926u) {
  const std::string name = "a.txt", data = "123456789";
  std::string z;
  put(z, 0x04034b50, 4); // local header
  put(z, 20, 2), put(z, 0, 2), put(z, 0, 2), put(z, 0, 2), put(z, 0, 2);
  put(z, crc, 4), put(z, data.size(), 4), put(z, data.size(), 4),
      put(z, name.size(), 2), put(z, 0, 2);
  z += name + data;
  const size_t cd = z.size();
  put(z, 0x02014b50, 4); // central directory header
  put(z, 20, 2), put(z, 20, 2), put(z, 0, 2), put(z, 0, 2), put(z, 0, 2),
      put(z, 0, 2);
  put(z, crc, 4), put(z, data.size(), 4), put(z, data.size(), 4),
      put(z, name.size(), 2), put(z, 0, 2), put(z, 0, 2);
  put(z, 0, 2), put(z, 0, 2), put(z, 0, 4), put(z, 0, 4);
  z += name;
  const size_t cd_size = z.size() - cd;
  put(z, 0x06054b50, 4); // end record
  put(z, 0, 2), put(z, 0, 2), put(z, 1, 2), put(z, 1, 2), put(z, cd_size, 4),
      put(z, cd, 4), put(z, 0, 2);
  return z;
}

std::string error_of(const std::string &bytes) {
  try {
    verify_zip_bytes(bytes, "x.pt", "a test archive");
  } catch (const cec::InputError &e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST_CASE("zip check: a hand-made archive with the right CRC passes, a wrong "
          "CRC names the entry",
          "[zip]") {
  CHECK(error_of(hand_zip()).empty());
  CHECK_THAT(error_of(hand_zip(0xCBF43927u)),
             Catch::Contains(
                 "x.pt: zip entry 'a.txt': expected intact data (a test "
                 "archive), found CRC-32 cbf43926 "
                 "over its bytes, cbf43927 recorded: the file is damaged"));
  std::string flipped = hand_zip();
  flipped[30 + 5 + 4] ^= 0x01; // one bit of the data
  CHECK_THAT(error_of(flipped), Catch::Contains("zip entry 'a.txt'") &&
                                    Catch::Contains("the file is damaged"));
  CHECK_THAT(
      error_of("short"),
      Catch::Contains(
          "x.pt: expected a zip archive (a test archive), found 5 bytes"));
  CHECK_THAT(error_of(std::string(100, 'x')),
             Catch::Contains("its end record"));
}

TEST_CASE("zip check: LibTorch's archives pass whole and fail on any damage or "
          "truncation",
          "[zip]") {
  // A torch::save archive (zip64 end records, stored tensors) and a TorchScript
  // module (deflated code).
  torch::serialize::OutputArchive ar;
  ar.write("w", torch::arange(1000, torch::kFloat32));
  std::ostringstream saved;
  ar.save_to(saved);
  torch::jit::Module m("__torch__.M");
  m.register_parameter("p", torch::ones({64}), false);
  m.define(
      "def forward(self, x: Tensor) -> Tensor:\n    return x * self.p + 1.0\n");
  std::ostringstream script;
  m.save(script);
  const torch::Tensor x = torch::linspace(-1, 1, 64);
  for (const std::string &bytes : {saved.str(), script.str()}) {
    const bool is_script = bytes == script.str();
    REQUIRE(error_of(bytes).empty());
    // Every 37th byte flipped, one at a time: refused, or (a byte no reader
    // uses: zip versions, times, LibTorch's alignment padding) loaded with
    // exactly the original contents.
    int refused = 0, harmless = 0;
    for (size_t i = 0; i < bytes.size(); i += 37) {
      std::string b = bytes;
      b[i] = static_cast<char>(b[i] ^ 0x5A);
      if (!error_of(b).empty()) {
        ++refused;
        continue;
      }
      INFO("byte " << i << " flipped and accepted");
      try {
        if (is_script) {
          std::istringstream in(b);
          torch::jit::Module loaded = torch::jit::load(in);
          CHECK(torch::equal(loaded.forward({x}).toTensor(), x + 1.0));
        } else {
          torch::serialize::InputArchive in;
          in.load_from(b.data(), b.size());
          torch::Tensor w;
          in.read("w", w);
          CHECK(torch::equal(w, torch::arange(1000, torch::kFloat32)));
        }
      } catch (const c10::Error &) {
        ++refused; // LibTorch's own refusal (the product turns it into an input
                   // error)
        continue;
      }
      ++harmless;
    }
    INFO(refused << " refused, " << harmless << " harmless");
    CHECK(refused > harmless);
    for (size_t keep :
         {size_t{0}, size_t{21}, bytes.size() / 2, bytes.size() - 1})
      CHECK_FALSE(error_of(bytes.substr(0, keep)).empty());
  }
}
