// The summary.json reader of `cec report` (cec/eval/summary): the strict flat-object parser and
// the typed read of a summary from it.
#include "cec/eval/summary.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cec::fuzz::init();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cec::fuzz::expect_clear_error("fuzz.json", [&] { (void)cec::eval::parse_flat_json_object(text, "fuzz.json"); });
  const std::string file = cec::fuzz::fresh_dir() + "/summary.json";
  cec::fuzz::write_file(file, text);
  cec::fuzz::expect_clear_error(file, [&] { (void)cec::eval::read_summary(file); });
  return 0;
}
