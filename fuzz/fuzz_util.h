// Shared parts of the libFuzzer targets (docs/reliability.md "Fuzzing"): a scratch folder in
// memory for the input file, and the rule every target enforces: a corrupt input may only end in a
// cec::InputError (or a cec::Error naming the file); any other exception, a signal, a hang or an
// allocation of absurd size is a finding (libFuzzer stops and writes the input as crash-*).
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

// Runs `read`. Returns normally when it succeeds or throws a clear input error; aborts with the
// exception's type and message otherwise. `names` is what a cec::Error's message must contain to
// count as clear (the file or the key that was read).
void expect_clear_error(const std::string& names, const std::function<void()>& read);

// The project's source folder (for the shipped configs a target starts from).
std::string source_dir();

}  // namespace cec::fuzz
