// Errors with context.
#include "cec/core/error.h"

namespace cec {

namespace {
std::string input_message(const std::string& where, const std::string& key,
                          const std::string& expected, const std::string& found) {
  std::string msg = where;
  if (!key.empty()) msg += (msg.empty() ? "" : ": ") + key;
  msg += ": expected " + expected + ", found " + found;
  return msg;
}
}  // namespace

InputError::InputError(std::string where, std::string key, std::string expected, std::string found)
    : Error(input_message(where, key, expected, found)), where_(std::move(where)), key_(std::move(key)) {}

void fail_input(const std::string& where, const std::string& key, const std::string& expected,
                const std::string& found) {
  throw InputError(where, key, expected, found);
}

void check(bool cond, const std::string& message) {
  if (!cond) throw Error(message);
}

}  // namespace cec
