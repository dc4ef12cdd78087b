// Command-line arguments of a subcommand.
#include "cec/core/args.h"

#include "cec/core/error.h"

namespace cec::core {

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& switches) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--", 0) == 0) {
      const auto eq = a.find('=');
      std::string flag = a, value;
      if (eq != std::string::npos) {
        flag = a.substr(0, eq);
        value = a.substr(eq + 1);
      } else if (!switches.count(a) && i + 1 < argv.size() && argv[i + 1].rfind("--", 0) != 0) {
        value = argv[++i];
      }
      flags_[flag] = value;
      ordered_.emplace_back(flag, value);
    } else if (a.find('=') != std::string::npos) {
      overrides_.push_back(a);
    } else {
      positionals_.push_back(a);
    }
  }
}

std::string Args::get(const std::string& flag, const std::string& fallback) const {
  auto it = flags_.find(flag);
  return it == flags_.end() ? fallback : it->second;
}

std::vector<std::string> Args::get_all(const std::string& flag) const {
  std::vector<std::string> out;
  for (const auto& [f, v] : ordered_)
    if (f == flag) out.push_back(v);
  return out;
}

double Args::get_double(const std::string& flag, double fallback) const {
  if (!has(flag)) return fallback;
  const std::string v = get(flag);
  try {
    size_t pos = 0;
    const double d = std::stod(v, &pos);
    if (pos == v.size()) return d;
  } catch (const std::exception&) {
  }
  fail_input("command line", flag, "a number", "'" + v + "'");
}

long long Args::get_int(const std::string& flag, long long fallback) const {
  if (!has(flag)) return fallback;
  const std::string v = get(flag);
  try {
    size_t pos = 0;
    const long long d = std::stoll(v, &pos);
    if (pos == v.size()) return d;
  } catch (const std::exception&) {
  }
  fail_input("command line", flag, "an integer", "'" + v + "'");
}

const std::string& Args::positional(size_t i, const std::string& what) const {
  if (i >= positionals_.size()) fail_input("command line", what, "an argument", "nothing");
  return positionals_[i];
}

void Args::allow_only(const std::set<std::string>& known) const {
  for (const auto& kv : flags_) {
    if (!known.count(kv.first)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      fail_input("command line", "flag " + kv.first, "one of: " + (list.empty() ? "(none)" : list), kv.first);
    }
  }
}

}  // namespace cec::core
