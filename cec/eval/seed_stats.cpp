// Results over training seeds (seed_stats.h).
#include "cec/eval/seed_stats.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "cec/core/error.h"

namespace cec::eval {

double t_quantile_975(int dof) {
  static const double table[] = {12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
                                 2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
                                 2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  check(dof >= 1, "t_quantile_975: at least one degree of freedom");
  if (dof <= 30) return table[dof - 1];
  const double z = 1.959964, z3 = z * z * z, z5 = z3 * z * z;
  return z + (z3 + z) / (4.0 * dof) + (5 * z5 + 16 * z3 + 3 * z) / (96.0 * dof * dof);
}

SeedInterval interval_over_seeds(const std::vector<double>& values) {
  SeedInterval s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return s;
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / s.n;
  s.lo = s.hi = s.mean;
  if (s.n < 2) return s;
  double ss = 0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  const double half = t_quantile_975(s.n - 1) * std::sqrt(ss / (s.n - 1)) / std::sqrt(static_cast<double>(s.n));
  s.lo = s.mean - half;
  s.hi = s.mean + half;
  return s;
}

SeedInterval paired_difference(const std::vector<double>& a, const std::vector<double>& b, const std::string& what) {
  if (a.size() != b.size())
    fail_input(what, "seeds", "the same seeds for both methods (" + std::to_string(a.size()) + ")",
               std::to_string(b.size()));
  std::vector<double> d(a.size());
  for (size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return interval_over_seeds(d);
}

std::string format_interval_pct(const SeedInterval& s, bool signed_mean) {
  char buf[96];
  const char* fmt = signed_mean ? "%+.1f" : "%.1f";
  std::snprintf(buf, sizeof buf, fmt, 100 * s.mean);
  std::string out = buf;
  if (s.n >= 2) {
    std::snprintf(buf, sizeof buf, " [%.1f, %.1f]", 100 * s.lo, 100 * s.hi);
    out += buf;
  }
  return out;
}

std::vector<double> success_by_part(const std::string& path, int parts) {
  check(parts >= 1, "success_by_part: at least one part");
  std::ifstream in(path);
  if (!in) fail_input(path, "episodes.csv", "the per-episode records of an evaluation", "no such file");
  std::string line;
  const std::string header = "run,level,difficulty,episode,test,return,success,length";
  if (!std::getline(in, line) || line != header) fail_input(path, "header", "'" + header + "'", "'" + line + "'");
  std::map<int, std::vector<int>> runs;  // run -> successes of its test episodes, in order
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    int run = 0, level = 0, episode = 0, test = 0, success = 0;
    double difficulty = 0, ret = 0;
    long long length = 0;
    if (std::sscanf(line.c_str(), "%d,%d,%lg,%d,%d,%lg,%d,%lld", &run, &level, &difficulty, &episode, &test, &ret,
                    &success, &length) != 8)
      fail_input(path, "line " + std::to_string(row), "8 comma-separated fields as the header says", "'" + line + "'");
    if (test) runs[run].push_back(success);
  }
  std::vector<double> wins(parts, 0), counts(parts, 0);
  for (const auto& [run, s] : runs) {
    const size_t n = s.size();
    for (size_t i = 0; i < n; ++i) {
      const size_t p = i * static_cast<size_t>(parts) / n;  // parts of (nearly) equal size, in order
      wins[p] += s[i];
      counts[p] += 1;
    }
  }
  if (runs.empty()) fail_input(path, "test", "at least one test episode", "none");
  std::vector<double> out(parts);
  for (int p = 0; p < parts; ++p) out[p] = counts[p] > 0 ? wins[p] / counts[p] : 0.0;
  return out;
}

}  // namespace cec::eval
