// Command-line arguments of a subcommand: positionals, --flag value / --flag=value / --switch,
// and key.sub=value config overrides (any argument with '=' that does not start with "--").
#pragma once
#include <map>
#include <set>
#include <string>
#include <vector>

namespace cec::core {

class Args {
 public:
  // `switches` are flags that take no value (for example "--resume").
  Args(const std::vector<std::string>& argv, const std::set<std::string>& switches = {});
  const std::vector<std::string>& positionals() const { return positionals_; }
  const std::vector<std::string>& overrides() const { return overrides_; }
  bool has(const std::string& flag) const { return flags_.count(flag) > 0; }
  std::string get(const std::string& flag, const std::string& fallback = "") const;
  // Every value of a flag given several times, in command-line order (get() returns the last).
  std::vector<std::string> get_all(const std::string& flag) const;
  // Names the flag in the error when the value is not a number.
  double get_double(const std::string& flag, double fallback) const;
  long long get_int(const std::string& flag, long long fallback) const;
  // The positional at `i`, or an error naming `what` when it is missing.
  const std::string& positional(size_t i, const std::string& what) const;
  // Fails on any flag not in `known`, listing the known ones.
  void allow_only(const std::set<std::string>& known) const;

 private:
  std::vector<std::string> positionals_, overrides_;
  std::map<std::string, std::string> flags_;
  std::vector<std::pair<std::string, std::string>> ordered_;  // every (flag, value) as given
};

}  // namespace cec::core
