// The episode store reader (cec/io/episode_store) on one corrupt episode file: the input is the
// bytes of ep-00000000.h5 in a store folder; the reader opens the store and reads every episode
// whole, as the loader and `cec dataset` do.
#include "cec/io/episode_store.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cec::fuzz::init();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string dir = cec::fuzz::fresh_dir() + "/store";
  std::filesystem::create_directories(dir);
  cec::fuzz::write_file(dir + "/cec_episode_store", "cec_episode_store 1\n");
  cec::fuzz::write_file(dir + "/ep-00000000.h5", data, size);
  cec::fuzz::expect_clear_error(dir, [&] {
    cec::io::EpisodeReader reader(dir);
    for (int64_t i = 0; i < reader.size(); ++i) {
      const cec::io::Episode e = reader.read(i);
      (void)reader.read_obs(i, e.obs.begin()->first, 0, 1);
    }
  });
  return 0;
}
