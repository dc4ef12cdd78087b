// The RoboMimic HDF5 reader (cec/io/robomimic) on a corrupt file: open, list the filter keys and
// their demos, read every demo with next_obs, as the curriculum resolver and the baselines do.
#include "cec/io/robomimic.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cec::fuzz::init();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file = cec::fuzz::fresh_dir() + "/demos.hdf5";
  cec::fuzz::write_file(file, data, size);
  cec::fuzz::expect_clear_error(file, [&] {
    if (!cec::io::is_robomimic_file(file)) return;
    cec::io::RoboMimicReader reader(file);
    for (const std::string& key : reader.filter_keys()) (void)reader.filter(key);
    cec::io::RoboMimicReadOptions options;
    options.next_obs = true;
    options.lowdim_float32 = true;
    for (const auto& demo : reader.demos()) (void)reader.read_demo(demo.name, {}, options);
  });
  return 0;
}
