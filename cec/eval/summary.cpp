// Evaluation summaries read back for tables.
#include "cec/eval/summary.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <set>

#include "cec/core/error.h"
#include "cec/core/fs.h"

namespace cec::eval {

namespace fs = std::filesystem;

std::string task_display_name(const std::string& task) {
  static const std::map<std::string, std::string> names{{"goal_maze", "Goal Maze"},
                                                        {"watermaze", "Watermaze"},
                                                        {"irreversible_path", "Irreversible Path"},
                                                        {"lift", "Lift"},
                                                        {"can", "Can"}};
  const auto it = names.find(task);
  return it == names.end() ? task : it->second;
}

namespace {

// A recursive-descent reader of one flat JSON object.
class FlatJsonParser {
 public:
  FlatJsonParser(const std::string& text, const std::string& where) : s_(text), where_(where) {}

  std::map<std::string, JsonValue> object() {
    std::map<std::string, JsonValue> out;
    skip_ws();
    expect('{', "'{' (a JSON object)");
    skip_ws();
    if (peek() == '}') {
      ++i_;
    } else {
      for (;;) {
        skip_ws();
        if (peek() != '"') fail("a key (a string in double quotes)");
        const size_t key_at = i_;
        const std::string key = string();
        if (out.count(key)) fail_at(key_at, "each key once", "a second '" + key + "'");
        skip_ws();
        expect(':', "':' after the key");
        skip_ws();
        out[key] = value(false);
        skip_ws();
        if (peek() == ',') {
          ++i_;
          continue;
        }
        expect('}', "',' or '}'");
        break;
      }
    }
    skip_ws();
    if (i_ < s_.size()) fail("nothing after the object");
    return out;
  }

 private:
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }

  std::string found_at(size_t at) const {
    if (at >= s_.size()) return "the end of the file";
    return "'" + s_.substr(at, 12) + "'";
  }
  [[noreturn]] void fail_at(size_t at, const std::string& expected, const std::string& found) const {
    fail_input(where_, "JSON at byte " + std::to_string(at), expected, found);
  }
  [[noreturn]] void fail(const std::string& expected) const { fail_at(i_, expected, found_at(i_)); }

  void expect(char c, const std::string& what) {
    if (peek() != c) fail(what);
    ++i_;
  }

  void skip_ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }

  static void append_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  unsigned hex4() {
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = peek();
      int d = -1;
      if (c >= '0' && c <= '9')
        d = c - '0';
      else if (c >= 'a' && c <= 'f')
        d = c - 'a' + 10;
      else if (c >= 'A' && c <= 'F')
        d = c - 'A' + 10;
      if (d < 0) fail("4 hex digits after \\u");
      v = v * 16 + static_cast<unsigned>(d);
      ++i_;
    }
    return v;
  }

  std::string string() {
    expect('"', "'\"'");
    std::string out;
    for (;;) {
      if (i_ >= s_.size()) fail("a closing '\"'");
      const char c = s_[i_];
      if (c == '"') {
        ++i_;
        return out;
      }
      if (static_cast<unsigned char>(c) < 0x20) fail("no control characters inside a string (escape them)");
      if (c != '\\') {
        out += c;
        ++i_;
        continue;
      }
      ++i_;
      const char e = peek();
      ++i_;
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          unsigned cp = hex4();
          if (cp >= 0xD800 && cp < 0xDC00 && peek() == '\\' && i_ + 1 < s_.size() && s_[i_ + 1] == 'u') {
            i_ += 2;
            const unsigned low = hex4();
            if (low < 0xDC00 || low >= 0xE000) fail("a low surrogate after a high one");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          append_utf8(out, cp);
          break;
        }
        default:
          --i_;
          fail("an escape: \\\" \\\\ \\/ \\b \\f \\n \\r \\t or \\uXXXX");
      }
    }
  }

  double number() {
    const size_t start = i_;
    auto digits = [&] {
      const size_t d = i_;
      while (std::isdigit(static_cast<unsigned char>(peek()))) ++i_;
      return i_ - d;
    };
    if (peek() == '-') ++i_;
    if (peek() == '0') {
      ++i_;
    } else if (digits() == 0) {
      fail_at(start, "a JSON value (string, number, true, false, null or array)", found_at(start));
    }
    if (peek() == '.') {
      ++i_;
      if (digits() == 0) fail("digits after '.'");
    }
    if (peek() == 'e' || peek() == 'E') {
      ++i_;
      if (peek() == '+' || peek() == '-') ++i_;
      if (digits() == 0) fail("digits in the exponent");
    }
    return std::strtod(s_.substr(start, i_ - start).c_str(), nullptr);
  }

  bool literal(const char* word) {
    const std::string w(word);
    if (s_.compare(i_, w.size(), w) != 0) return false;
    i_ += w.size();
    return true;
  }

  JsonValue value(bool in_array) {
    JsonValue v;
    const size_t start = i_;
    const char c = peek();
    if (c == '"') {
      v.kind = JsonValue::Kind::String;
      v.text = string();
    } else if (c == '[') {
      if (in_array) fail("a scalar (nested arrays are not part of a summary)");
      v.kind = JsonValue::Kind::Array;
      ++i_;
      skip_ws();
      if (peek() == ']') {
        ++i_;
      } else {
        for (;;) {
          skip_ws();
          value(true);
          skip_ws();
          if (peek() == ',') {
            ++i_;
            continue;
          }
          expect(']', "',' or ']'");
          break;
        }
      }
    } else if (c == '{') {
      fail("a scalar or an array (nested objects are not part of a summary)");
    } else if (literal("true")) {
      v.kind = JsonValue::Kind::Bool;
      v.boolean = true;
    } else if (literal("false")) {
      v.kind = JsonValue::Kind::Bool;
    } else if (literal("null")) {
      v.kind = JsonValue::Kind::Null;
    } else {
      v.kind = JsonValue::Kind::Number;
      v.number = number();
    }
    v.raw = s_.substr(start, i_ - start);
    return v;
  }

  const std::string& s_;
  std::string where_;
  size_t i_ = 0;
};

std::string describe(const JsonValue& v) {
  std::string raw = v.raw.size() > 40 ? v.raw.substr(0, 37) + "..." : v.raw;
  switch (v.kind) {
    case JsonValue::Kind::String:
      return "the string " + raw;
    case JsonValue::Kind::Number:
      return "the number " + raw;
    case JsonValue::Kind::Bool:
      return "the boolean " + raw;
    case JsonValue::Kind::Null:
      return "null";
    case JsonValue::Kind::Array:
      return "the array " + raw;
  }
  return raw;
}

// Typed access to the fields of one summary, with errors naming the file and key.
struct Fields {
  const std::string& file;
  const std::map<std::string, JsonValue>& map;

  const JsonValue* find(const std::string& key) const {
    const auto it = map.find(key);
    return it == map.end() ? nullptr : &it->second;
  }
  [[noreturn]] void missing(const std::string& key, const std::string& expected) const {
    fail_input(file, key, expected, "no such key");
  }
  std::string str(const std::string& key, bool non_empty = true) const {
    const JsonValue* v = find(key);
    const std::string expected = non_empty ? "a non-empty string" : "a string";
    if (!v) missing(key, expected);
    if (v->kind != JsonValue::Kind::String || (non_empty && v->text.empty()))
      fail_input(file, key, expected, describe(*v));
    return v->text;
  }
  double num(const std::string& key, double lo, double hi, const std::string& expected) const {
    const JsonValue* v = find(key);
    if (!v) missing(key, expected);
    if (v->kind != JsonValue::Kind::Number || !(v->number >= lo && v->number <= hi))
      fail_input(file, key, expected, describe(*v));
    return v->number;
  }
  MeanStd mean_std(const std::string& prefix, const std::string& why) const {
    MeanStd m;
    m.mean = num(prefix + "_mean", 0, 1, "a number in [0, 1]" + why);
    m.std = num(prefix + "_std", 0, 1, "a number in [0, 1]" + why);
    return m;
  }
};

}  // namespace

std::map<std::string, JsonValue> parse_flat_json_object(const std::string& text, const std::string& where) {
  return FlatJsonParser(text, where).object();
}

Summary read_summary(const std::string& path) {
  if (!core::file_exists(path))
    fail_input(path, "summary.json", "an evaluation summary (from cec eval)", "no such file");
  const std::string text = core::read_text(path);
  const auto map = parse_flat_json_object(text, path);
  const Fields f{path, map};
  Summary s;
  s.file = path;
  s.folder = fs::path(path).parent_path().string();
  if (s.folder.empty()) s.folder = ".";
  s.method = f.str("method");
  s.task = f.str("task");
  if (const JsonValue* suite = f.find("suite")) {
    s.suite = f.str("suite");
    if (s.suite != "maze" && s.suite != "manip") fail_input(path, "suite", "one of: maze, manip", describe(*suite));
  } else {
    s.suite = s.task == "lift" || s.task == "can" ? "manip" : "maze";
  }
  s.setting = f.find("setting") ? f.str("setting", false) : "";
  if (s.setting.empty()) s.setting = task_display_name(s.task);
  s.runs = static_cast<int>(f.num("runs", 1, 1e9, "an integer >= 1"));
  if (f.find("runs")->number != std::floor(f.find("runs")->number))
    fail_input(path, "runs", "an integer >= 1", describe(*f.find("runs")));

  std::string stored_rule;
  if (const JsonValue* rule = f.find("paper_rule")) {
    stored_rule = f.str("paper_rule");
    if (stored_rule != "window" && stored_rule != "plain")
      fail_input(path, "paper_rule", "one of: window, plain", describe(*rule));
  }
  // robomimic's protocol on manip, whatever an older summary said.
  s.rule = s.suite == "manip" ? "plain" : (stored_rule.empty() ? "window" : stored_rule);
  if (f.find("paper_score_mean") && stored_rule == s.rule) {
    s.score = f.mean_std("paper_score", "");
  } else if (s.rule == "plain") {
    s.score = f.mean_std("plain_success", " (the plain success rate: the paper's rule for this summary)");
  } else {
    s.score = f.mean_std("success", " (the sliding-window score: the paper's rule for this summary)");
  }
  return s;
}

std::vector<std::string> find_summaries(const std::vector<std::string>& roots) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  size_t found = 0;  // under the current root, listed before or not
  const auto add = [&](const fs::path& p) {
    ++found;
    std::error_code ec;
    const std::string key = fs::weakly_canonical(p, ec).string();
    if (seen.insert(ec ? p.string() : key).second) out.push_back(p.string());
  };
  const auto is_step_folder = [](const std::string& name) {
    return name.size() > 5 && name.compare(0, 5, "step_") == 0 && std::all_of(name.begin() + 5, name.end(), [](char c) {
             return std::isdigit(static_cast<unsigned char>(c));
           });
  };
  std::function<void(const fs::path&, int)> visit = [&](const fs::path& dir, int depth) {
    if (fs::is_regular_file(dir / "summary.json")) {
      add(dir / "summary.json");
      return;
    }
    if (depth > 32) return;  // a symlink loop
    std::vector<fs::path> subs;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_directory(ec) && !is_step_folder(it->path().filename().string())) subs.push_back(it->path());
    std::sort(subs.begin(), subs.end());
    for (const auto& sub : subs) visit(sub, depth + 1);
  };
  for (const auto& root : roots) {
    found = 0;
    const fs::path p(root);
    if (fs::is_regular_file(p)) {
      if (p.filename() != "summary.json")
        fail_input("command line", "RUN_DIRS", "evaluation folders, folders holding them, or summary.json files",
                   "the file '" + root + "'");
      add(p);
    } else if (fs::is_directory(p)) {
      visit(p, 0);
    } else {
      fail_input("command line", "RUN_DIRS", "evaluation folders or folders holding them",
                 "'" + root + "' (no such folder)");
    }
    if (found == 0)
      fail_input(root, "summary.json", "at least one evaluation summary under the folder (step_<N>/ folders skipped)",
                 "none");
  }
  return out;
}

}  // namespace cec::eval
