// A minimal JSON object writer for benchmark lines and result files (one object per line).
#pragma once
#include <sstream>
#include <string>
#include <type_traits>

namespace cec::core {

class JsonLine {
 public:
  JsonLine& add(const std::string& key, const std::string& value);
  JsonLine& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
  JsonLine& add(const std::string& key, bool value);
  JsonLine& add(const std::string& key, double value);
  template <class T, class = std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>>>
  JsonLine& add(const std::string& key, T value) {
    return add_raw(key, std::to_string(value));
  }
  // Adds an already-serialised JSON value (object, array).
  JsonLine& add_raw(const std::string& key, const std::string& json);
  std::string str() const { return "{" + body_ + "}"; }

 private:
  std::string body_;
};

std::string json_escape(const std::string& s);
// A double as JSON: the shortest %g form (6 significant digits at least) that reads back as the
// same double; "null" for NaN and infinities.
std::string json_number(double value);

}  // namespace cec::core
