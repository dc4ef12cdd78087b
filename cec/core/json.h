// The project's one JSON writer: objects for benchmark lines, result files, listings and export
// metadata, in one format: `{"key": value, "key": value}` (", " and ": " separators, the keys in
// the order added), strings escaped by json_escape, numbers by json_number (the shortest form that
// reads back as the same double). nlohmann-json is the reader.
#pragma once
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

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
  // A nested object, and an array of objects.
  JsonLine& add(const std::string& key, const JsonLine& object) { return add_raw(key, object.str()); }
  JsonLine& add(const std::string& key, const std::vector<JsonLine>& objects);
  // Adds an already-serialised JSON value (object, array).
  JsonLine& add_raw(const std::string& key, const std::string& json);
  std::string str() const { return "{" + body_ + "}"; }

  // An object written before (one line of this writer's, read back from `where`) that further
  // keys extend; a cec::Error naming `where` when the text is not an object.
  static JsonLine extending(const std::string& object_text, const std::string& where);

 private:
  std::string body_;
};

std::string json_escape(const std::string& s);
// A double as JSON: the shortest %g form (6 significant digits at least) that reads back as the
// same double; "null" for NaN and infinities.
std::string json_number(double value);

}  // namespace cec::core
