// A minimal JSON object writer.
#include "cec/core/json.h"

#include <cmath>
#include <cstdio>
#include <cctype>
#include <cstdlib>

#include "cec/core/error.h"

namespace cec::core {

std::string json_escape(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

JsonLine& JsonLine::add_raw(const std::string& key, const std::string& json) {
  if (!body_.empty()) body_ += ", ";
  body_ += json_escape(key) + ": " + json;
  return *this;
}

JsonLine& JsonLine::add(const std::string& key, const std::vector<JsonLine>& objects) {
  std::string array = "[";
  for (size_t i = 0; i < objects.size(); ++i) array += (i ? ", " : "") + objects[i].str();
  return add_raw(key, array + "]");
}

JsonLine JsonLine::extending(const std::string& object_text, const std::string& where) {
  size_t begin = object_text.find_first_not_of(" \t\r\n");
  size_t end = object_text.find_last_not_of(" \t\r\n");
  check(begin != std::string::npos && object_text[begin] == '{' && object_text[end] == '}',
        where + ": expected a JSON object, found " + (begin == std::string::npos ? "an empty file" : "other text"));
  JsonLine out;
  const size_t inner = object_text.find_first_not_of(" \t\r\n", begin + 1);
  if (inner < end) out.body_ = object_text.substr(inner, end - inner);
  while (!out.body_.empty() && std::isspace(static_cast<unsigned char>(out.body_.back()))) out.body_.pop_back();
  return out;
}

JsonLine& JsonLine::add(const std::string& key, const std::string& value) {
  return add_raw(key, json_escape(value));
}

JsonLine& JsonLine::add(const std::string& key, bool value) { return add_raw(key, value ? "true" : "false"); }

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  // The fewest significant digits (6 at least) that read back as the same double: a summary read
  // by `cec report` must give the digits the writer printed (0.0175 written as "0.0175" reads back
  // 1.75e-2 + 1.7e-18 and prints 1.8 where the evaluation printed 1.7).
  char buf[64];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

JsonLine& JsonLine::add(const std::string& key, double value) { return add_raw(key, json_number(value)); }

}  // namespace cec::core
