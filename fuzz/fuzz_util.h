// Shared parts of the fuzz readers (docs/reliability.md "Fuzzing"): a scratch folder in memory
// for the input file, and the rule every reader is held to: a corrupt input may only end in a
// cec::InputError (or a cec::Error naming the file); any other exception is a finding, as are a
// signal, a hang or an allocation of absurd size (caught by libFuzzer and the sanitizers).
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace cec::fuzz {

// Quiet logging, one LibTorch thread, HDF5's error stack off: what every target's
// LLVMFuzzerInitialize calls.
void init();

// An empty folder of this process (under /dev/shm when present), emptied on every call.
std::string fresh_dir();

// Writes `size` bytes to `path` (whole, or aborts: the scratch folder must work).
void write_file(const std::string& path, const uint8_t* data, size_t size);
void write_file(const std::string& path, const std::string& text);

// Runs `read`: "" when it succeeds or throws a clear input error, otherwise the escaped
// exception's type and message. `names` is what a cec::Error's message must contain to count as
// clear (the file that was read).
std::string expect_clear_error(const std::string& names, const std::function<void()>& read);

// The project's source folder (for the shipped configs a reader starts from).
std::string source_dir();

}  // namespace cec::fuzz
