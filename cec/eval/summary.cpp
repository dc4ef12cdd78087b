// Evaluation summaries read back for tables.
#include "cec/eval/summary.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <set>

#include <nlohmann/json.hpp>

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

// One value of the object as JsonValue; nested objects and arrays inside arrays are refused.
JsonValue flat_value(const nlohmann::json& j, bool in_array, const std::string& where, const std::string& key) {
  JsonValue v;
  v.raw = j.dump();
  switch (j.type()) {
    case nlohmann::json::value_t::string:
      v.kind = JsonValue::Kind::String;
      v.text = j.get<std::string>();
      break;
    case nlohmann::json::value_t::boolean:
      v.kind = JsonValue::Kind::Bool;
      v.boolean = j.get<bool>();
      break;
    case nlohmann::json::value_t::null:
      v.kind = JsonValue::Kind::Null;
      break;
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float:
      v.kind = JsonValue::Kind::Number;
      v.number = j.get<double>();
      break;
    case nlohmann::json::value_t::array:
      if (in_array) fail_input(where, key, "a scalar (nested arrays are not part of a summary)", "an array in the array");
      v.kind = JsonValue::Kind::Array;
      for (const auto& e : j) flat_value(e, true, where, key);
      break;
    default:
      fail_input(where, key, "a scalar or an array (nested objects are not part of a summary)",
                 j.is_object() ? "an object" : "binary data");
  }
  return v;
}

// "JSON at byte N: expected E, found F" from nlohmann's "parse error at line L, column C: syntax
// error while parsing X - unexpected F; expected E" (other messages: expected RFC 8259 JSON).
[[noreturn]] void fail_syntax(const std::string& where, const nlohmann::json::parse_error& e, size_t size) {
  std::string why = e.what();
  if (const size_t tag = why.find("] "); tag != std::string::npos) why = why.substr(tag + 2);
  const std::string key = "JSON at byte " + std::to_string(e.byte == 0 ? 0 : e.byte - 1);
  if (size == 0 || e.byte > size) fail_input(where, key, "'{' (a JSON object) and its end", "the end of the file");
  const size_t body = why.find(": "), dash = why.find(" - "), semi = why.rfind("; expected ");
  if (body != std::string::npos && dash != std::string::npos && semi != std::string::npos && dash < semi) {
    std::string found = why.substr(dash + 3, semi - dash - 3);
    if (found.rfind("unexpected ", 0) == 0) found = found.substr(11);
    fail_input(where, key, why.substr(semi + 11), found + " (" + why.substr(body + 2, dash - body - 2) + ")");
  }
  fail_input(where, key, "RFC 8259 JSON", why);
}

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
  // nlohmann/json (RFC 8259, UTF-8 checked); its callback sees every key, which is how a key
  // written twice is refused instead of the last one silently winning.
  std::set<std::string> keys;
  const auto on_event = [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    if (event == nlohmann::json::parse_event_t::key && depth == 1 && !keys.insert(parsed.get<std::string>()).second)
      fail_input(where, parsed.get<std::string>(), "each key once", "a second '" + parsed.get<std::string>() + "'");
    return true;
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, on_event);
  } catch (const nlohmann::json::parse_error& e) {
    fail_syntax(where, e, text.size());
  }
  if (!j.is_object())
    fail_input(where, "JSON", "'{' (a JSON object)", std::string("a JSON ") + j.type_name());
  std::map<std::string, JsonValue> out;
  for (const auto& [key, value] : j.items()) out[key] = flat_value(value, false, where, key);
  return out;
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
  s.source = f.find("source") ? f.str("source", false) : "";
  s.window = f.find("success_mean") ? f.mean_std("success", "") : s.score;
  if (f.find("plain_success_mean")) s.plain = f.mean_std("plain_success", "");
  if (const JsonValue* seed = f.find("training_seed")) {
    const double v = f.num("training_seed", 0, 1e15, "an integer >= 0");
    if (v != std::floor(v)) fail_input(path, "training_seed", "an integer >= 0", describe(*seed));
    s.training_seed = static_cast<int64_t>(v);
  }
  return s;
}

MethodResult Summary::result() const {
  MethodResult r;
  r.method = method;
  r.score = window;
  r.runs = runs;
  r.source = source;
  r.plain = plain;
  r.scored_by_window = rule == "window";
  return r;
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
