// Every reader of outside bytes, as the fuzz targets (fuzz/fuzz_target.cpp) and the regression
// test (tests/fuzz/test_fuzz_regressions.cpp) feed them: the input written where the product
// would find it, then read as the product reads it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cec::fuzz {

// json, config, overrides, episode_store, robomimic, checkpoint, policy.
const std::vector<std::string>& reader_names();

// Feeds `data` to the reader `name`. Returns "" when the input was read, or refused with a clear
// input error (a cec::InputError, or a cec::Error naming the file); otherwise a description of
// what escaped (another exception type, or an error that does not name the input).
std::string feed(const std::string& name, const uint8_t* data, size_t size);

}  // namespace cec::fuzz
