// The YAML config readers of every command (cec/config): the input's first byte picks the
// command, the rest is the config file's text. Each is read as its command reads it: loaded, bound
// to its options struct, validated, and written back (config.yaml of a run).
#include "fuzz_config_read.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cec::fuzz::init();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string file = cec::fuzz::fresh_dir() + "/config.yaml";
  cec::fuzz::write_file(file, data + 1, size - 1);
  cec::fuzz::expect_clear_error(file, [&] { cec::fuzz::read_config(data[0] % cec::fuzz::kConfigKinds, file, {}); });
  return 0;
}
