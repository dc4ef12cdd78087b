// Errors with context. Every input error names where it came from (file, key), what was
// expected and what was found, so a user can fix the input without reading the code.
#pragma once
#include <stdexcept>
#include <string>

namespace cec {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown for bad user input (files, configs, CLI arguments, observations given to a policy).
class InputError : public Error {
 public:
  InputError(std::string where, std::string key, std::string expected, std::string found);
  const std::string& where() const { return where_; }
  const std::string& key() const { return key_; }

 private:
  std::string where_, key_;
};

// "<where>: <key>: expected <expected>, found <found>"
[[noreturn]] void fail_input(const std::string& where, const std::string& key,
                             const std::string& expected, const std::string& found);

// Throws cec::Error(message) when cond is false; for internal invariants and API misuse.
void check(bool cond, const std::string& message);

}  // namespace cec
