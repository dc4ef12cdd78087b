// `cec dataset info FILE`: a summary of an episode store (folder) or a RoboMimic HDF5 file:
// counts per task / difficulty / stage or per filter key, lengths, success rates, obs keys.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cec/cli/command.h"
#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/io/episode_store.h"
#include "cec/io/robomimic.h"

namespace {

// Episode count, lengths and successes of one group of episodes.
struct Tally {
  int64_t count = 0, successes = 0, min_len = 0, max_len = 0;
  double sum_len = 0, sum_return = 0;
  bool has_success = true;
  const char* noun = "episodes";

  void add(int64_t length, bool success, double ret) {
    min_len = count == 0 ? length : std::min(min_len, length);
    max_len = count == 0 ? length : std::max(max_len, length);
    ++count;
    successes += success ? 1 : 0;
    sum_len += static_cast<double>(length);
    sum_return += ret;
  }
  std::string str() const {
    char buf[200];
    if (has_success) {
      std::snprintf(buf, sizeof buf, "%6lld %s  length min/mean/max %lld/%.1f/%lld  success %5.1f%%  mean return %.3f",
                    static_cast<long long>(count), noun, static_cast<long long>(min_len), sum_len / count,
                    static_cast<long long>(max_len), 100.0 * successes / count, sum_return / count);
    } else {
      std::snprintf(buf, sizeof buf, "%6lld demos  length min/mean/max %lld/%.1f/%lld  mean return %.3f",
                    static_cast<long long>(count), static_cast<long long>(min_len), sum_len / count,
                    static_cast<long long>(max_len), sum_return / count);
    }
    return buf;
  }
};

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void print_table(const std::string& title, const std::map<std::string, Tally>& rows) {
  std::printf("%s:\n", title.c_str());
  for (const auto& [name, t] : rows) std::printf("  %-24s %s\n", name.c_str(), t.str().c_str());
}

void store_info(const std::string& path, int64_t max_stages) {
  const cec::io::EpisodeReader reader(path);
  const auto& eps = reader.episodes();
  std::printf("episode store %s (format %lld): %lld episodes\n", path.c_str(),
              static_cast<long long>(cec::io::kEpisodeStoreVersion), static_cast<long long>(eps.size()));
  if (eps.empty()) return;
  Tally all;
  std::map<std::string, Tally> by_task;
  std::map<std::pair<std::string, double>, Tally> by_difficulty;  // numeric order of levels
  std::set<int64_t> updates;
  for (const auto& e : eps) {
    all.add(e.length, e.success, e.episode_return);
    by_task[e.task].add(e.length, e.success, e.episode_return);
    by_difficulty[{e.task, e.difficulty}].add(e.length, e.success, e.episode_return);
    updates.insert(e.stage_update);
  }
  print_table("all", {{"(every episode)", all}});
  print_table("per task", by_task);
  std::printf("per task @ difficulty:\n");
  for (const auto& [key, t] : by_difficulty) {
    std::printf("  %-24s %s\n", (key.first + " @ " + number(key.second)).c_str(), t.str().c_str());
  }
  // Learning stages: every PPO update index when few, else equal-count ranges of updates.
  const std::vector<int64_t> u(updates.begin(), updates.end());
  const size_t bins = std::min<size_t>(u.size(), static_cast<size_t>(std::max<int64_t>(1, max_stages)));
  // Keyed by bin so that stages print in learning order (not as sorted strings).
  std::map<size_t, Tally> by_bin;
  std::vector<std::string> bin_label(bins);
  std::vector<size_t> bin_of(u.size());
  for (size_t b = 0; b < bins; ++b) {
    const size_t lo = b * u.size() / bins, hi = (b + 1) * u.size() / bins - 1;
    char label[64];
    if (lo == hi) {
      std::snprintf(label, sizeof label, "update %lld", static_cast<long long>(u[lo]));
    } else {
      std::snprintf(label, sizeof label, "updates %lld..%lld", static_cast<long long>(u[lo]), static_cast<long long>(u[hi]));
    }
    bin_label[b] = label;
    for (size_t k = lo; k <= hi; ++k) bin_of[k] = b;
  }
  for (const auto& e : eps) {
    const size_t k = static_cast<size_t>(std::lower_bound(u.begin(), u.end(), e.stage_update) - u.begin());
    by_bin[bin_of[k]].add(e.length, e.success, e.episode_return);
  }
  std::printf("per learning stage (PPO update; -1 = unknown):\n");
  for (const auto& [b, t] : by_bin) std::printf("  %-24s %s\n", bin_label[b].c_str(), t.str().c_str());
  std::map<std::string, std::set<std::string>> specs;
  std::map<std::string, std::set<std::string>> action_specs;
  for (const auto& e : eps) {
    for (const auto& [key, spec] : e.obs_specs) specs[key].insert(spec.str());
    action_specs["actions"].insert(e.action_spec.str());
  }
  std::printf("observation keys (per step):\n");
  for (const auto& [key, s] : specs) {
    std::string all_specs;
    for (const auto& x : s) all_specs += (all_specs.empty() ? "" : " | ") + x;
    std::printf("  %-24s %s\n", key.c_str(), all_specs.c_str());
  }
  for (const auto& [key, s] : action_specs) {
    std::string all_specs;
    for (const auto& x : s) all_specs += (all_specs.empty() ? "" : " | ") + x;
    std::printf("  %-24s %s\n", key.c_str(), all_specs.c_str());
  }
}

void robomimic_info(const std::string& path, bool check_values) {
  const cec::io::RoboMimicReader reader(path);
  std::printf("RoboMimic file %s: %zu demos, %lld samples, actions [N,%lld]\n", path.c_str(), reader.demos().size(),
              static_cast<long long>(reader.total()), static_cast<long long>(reader.action_dim()));
  std::string env = reader.env_args();
  for (char& c : env) {
    if (c == '\n') c = ' ';
  }
  if (env.size() > 200) env = env.substr(0, 200) + "...";
  std::printf("env_args: %s\n", env.c_str());
  std::map<std::string, int64_t> length;
  Tally all;
  all.has_success = check_values;
  all.noun = "demos";
  std::map<std::string, double> returns;
  std::map<std::string, bool> success;
  for (const auto& d : reader.demos()) {
    length[d.name] = d.num_samples;
    double ret = 0;
    bool ok = false;
    if (check_values) {
      // RoboMimic rewards are sparse: a demo succeeded when it earned a positive reward.
      const cec::io::RoboMimicDemo demo = reader.read_demo(d.name);
      ret = demo.rewards.sum().item<double>();
      ok = demo.rewards.max().item<double>() > 0;
    }
    returns[d.name] = ret;
    success[d.name] = ok;
    all.add(d.num_samples, ok, ret);
  }
  std::map<std::string, Tally> by_key{{"(all demos)", all}};
  for (const auto& key : reader.filter_keys()) {
    Tally t;
    t.has_success = check_values;
    t.noun = "demos";
    for (const auto& name : reader.filter(key)) t.add(length[name], success[name], returns[name]);
    by_key[key] = t;
  }
  print_table(check_values ? "per filter key (every value checked)" : "per filter key (rewards not read: use --check for returns and success)",
              by_key);
  std::printf("observation keys (per step):\n");
  for (const auto& [key, spec] : reader.obs_specs()) {
    const bool image = spec.dtype == cec::core::DType::kUInt8 && spec.shape.size() == 3;
    std::printf("  %-28s %s%s\n", key.c_str(), spec.str().c_str(), image ? " (image, HWC)" : "");
  }
}

}  // namespace

CEC_COMMAND("dataset info", "summarise an episode store or a RoboMimic HDF5 file",
            "cec dataset info PATH [--stages N] [--check]\n"
            "  PATH        an episode store folder (written by `cec collect ppo`) or a RoboMimic .hdf5 file\n"
            "  --stages N  group learning stages into at most N ranges of PPO updates (default 10)\n"
            "  --check     read every value (NaN/inf, RoboMimic actions within [-1, 1]) and report returns\n",
            [](const std::vector<std::string>& argv) {
              const cec::core::Args args(argv, {"--check"});
              args.allow_only({"--stages", "--check"});
              const std::string path = args.positional(0, "PATH (an episode store folder or a RoboMimic file)");
              const bool check_values = args.has("--check");
              if (cec::io::is_episode_store(path)) {
                store_info(path, args.get_int("--stages", 10));
                if (check_values) {
                  const cec::io::EpisodeReader reader(path);
                  for (int64_t i = 0; i < reader.size(); ++i) reader.read(i);
                  std::printf("every value checked: finite\n");
                }
              } else if (std::filesystem::is_directory(path)) {
                cec::fail_input(path, "", "an episode store folder or a RoboMimic file", "a folder that is not a store");
              } else {
                robomimic_info(path, check_values);
              }
              return 0;
            });
