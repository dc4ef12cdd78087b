// Charts through gnuplot: script generation and the gnuplot process.
#include "cec/core/plot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

extern char** environ;

#include "cec/core/error.h"
#include "cec/core/fs.h"

namespace cec::core {

namespace {

// A colour-blind-safe palette (Okabe-Ito, then Tableau), repeating after the last.
std::string colour(size_t i) {
  static const char* palette[] = {"#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9",
                                  "#F0E442", "#000000", "#8C564B", "#7F7F7F", "#BCBD22", "#17BECF"};
  return palette[i % (sizeof palette / sizeof palette[0])];
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

bool finite_at(const std::vector<double>& v, size_t i) { return i < v.size() && std::isfinite(v[i]); }

// A double-quoted gnuplot string (where "\n" breaks a line): `text` wrapped at spaces into lines of
// at most `max_chars` characters (a longer word keeps its own line).
std::string wrapped_quote(const std::string& text, size_t max_chars, size_t* n_lines = nullptr) {
  std::vector<std::string> lines;
  std::string line, word;
  for (size_t c = 0; c <= text.size(); ++c) {
    if (c == text.size() || text[c] == ' ' || text[c] == '\n') {
      if (!line.empty() && line.size() + 1 + word.size() > max_chars) lines.push_back(line), line.clear();
      if (!word.empty()) line += (line.empty() ? "" : " ") + word;
      word.clear();
    } else {
      word += text[c];
    }
  }
  if (!line.empty()) lines.push_back(line);
  if (n_lines) *n_lines = std::max(*n_lines, lines.size());
  std::string out = "\"";
  for (size_t l = 0; l < lines.size(); ++l) {
    if (l) out += "\\n";
    for (char ch : lines[l]) {
      if (ch == '\\' || ch == '"') out += '\\';
      out += ch;
    }
  }
  return out + "\"";
}

// The terminal (pngcairo when this gnuplot has it, else libgd's png), UTF-8 texts, the output.
std::string preamble(int width, int height, const std::string& output) {
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  return "# Written by cec (cec/core/plot.cpp); edit and run `gnuplot " + chart_script_path(output) +
         "` to restyle.\n"
         "set encoding utf8\n"
         "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
         "  set terminal pngcairo size " + size + " font 'sans,10' noenhanced\n"
         "} else {\n"
         "  set terminal png truecolor size " + size + " noenhanced\n"
         "}\n"
         "set output " + gnuplot_quote(output) + "\n";
}

std::string labels(const std::string& title, const std::string& x, const std::string& y) {
  std::string s;
  if (!title.empty()) s += "set title " + gnuplot_quote(title) + " noenhanced\n";
  if (!x.empty()) s += "set xlabel " + gnuplot_quote(x) + " noenhanced\n";
  if (!y.empty()) s += "set ylabel " + gnuplot_quote(y) + " noenhanced\n";
  return s;
}

std::string range(const char* axis, double lo, double hi) {
  if (!std::isfinite(lo) && !std::isfinite(hi)) return "";
  return std::string("set ") + axis + " [" + (std::isfinite(lo) ? num(lo) : "*") + ":" +
         (std::isfinite(hi) ? num(hi) : "*") + "]\n";
}

// A named inline data block; returns false (and writes nothing) when it has no rows.
bool datablock(std::string& script, const std::string& name, const std::string& rows, const std::string& header) {
  if (rows.empty()) return false;
  script += "$" + name + " << EOD\n# " + header + "\n" + rows + "EOD\n";
  return true;
}

std::string plot_command(const std::vector<std::string>& elements) {
  if (elements.empty()) return "plot NaN notitle\n";  // a chart without data still renders its axes
  std::string s = "plot ";
  for (size_t i = 0; i < elements.size(); ++i) s += (i ? ", \\\n     " : "") + elements[i];
  return s + "\n";
}

// Runs `gnuplot script` (posix_spawnp: safe from the multi-threaded trainers, where fork is not),
// returning its exit status and stderr; a binary that cannot be started is status 127.
int run_gnuplot(const std::string& binary, const std::string& script, std::string& err) {
  int pipe_fd[2];
  if (::pipe2(pipe_fd, O_CLOEXEC) != 0)
    throw Error(std::string("cannot create a pipe for gnuplot: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 2);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[1]);
  // Nothing else of this process reaches gnuplot: no open data file, and no lock on one.
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);
  std::vector<char*> argv{const_cast<char*>(binary.c_str()), const_cast<char*>(script.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fd[1]);
  if (rc != 0) {
    ::close(pipe_fd[0]);
    err = "cannot run '" + binary + "': " + std::strerror(rc) +
          " (install Debian's gnuplot-nox: scripts/setup.sh, or set CEC_GNUPLOT to the gnuplot binary)";
    return 127;
  }
  char buf[4096];
  for (ssize_t n; (n = ::read(pipe_fd[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    if (err.size() < 16384) err.append(buf, static_cast<size_t>(n));
  }
  ::close(pipe_fd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

template <class Chart>
void render(const Chart& chart, const std::string& png, const PlotOptions& options) {
  std::string binary = options.gnuplot;
  if (binary.empty()) {
    const char* env = std::getenv("CEC_GNUPLOT");
    binary = env && *env ? env : "gnuplot";
  }
  // The saved script writes the PNG itself; the one gnuplot runs now writes PNG.tmp, renamed over
  // the PNG only once gnuplot succeeded (a failed chart leaves the old one).
  atomic_write_text(chart_script_path(png), gnuplot_script(chart, png));
  atomic_write(png, [&](const std::string& tmp) {
    const std::string run_script = tmp + ".gp";
    atomic_write_text(run_script, gnuplot_script(chart, tmp));
    std::string err;
    const int code = run_gnuplot(binary, run_script, err);
    std::error_code ec;
    std::filesystem::remove(run_script, ec);
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    if (code != 0)
      throw Error(png + ": gnuplot failed (" + binary + ", exit " + std::to_string(code) + "): " +
                  (err.empty() ? "no message" : err) + " [script: " + chart_script_path(png) + "]");
    if (!std::filesystem::exists(tmp) || std::filesystem::file_size(tmp) == 0)
      throw Error(png + ": gnuplot wrote no image: " + (err.empty() ? "no message" : err) + " [script: " +
                  chart_script_path(png) + "]");
  });
}

}  // namespace

std::string chart_script_path(const std::string& png_path) {
  const std::filesystem::path p(png_path);
  return p.extension() == ".png" ? std::filesystem::path(p).replace_extension(".gp").string() : png_path + ".gp";
}

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "''";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "'";
}

std::string gnuplot_script(const BarChart& c, const std::string& output) {
  const size_t n_groups = c.groups.size(), n_series = c.series.size();
  for (const auto& s : c.series)
    check(s.value.size() == n_groups, "bar chart '" + c.title + "': series '" + s.label + "' has " +
                                          std::to_string(s.value.size()) + " values for " +
                                          std::to_string(n_groups) + " groups");
  std::string g = preamble(c.width, c.height, output) + labels(c.title, c.x_label, c.y_label);
  // Bars of a group share 80 % of its unit width, centred on the group's x.
  const double bar_w = 0.8 / std::max<size_t>(1, n_series);
  g += "set boxwidth " + num(bar_w * 0.92) + " absolute\n"
       "set style fill solid 0.85 border lc rgb '#333333'\n"
       "set grid ytics lc rgb '#dddddd' lt 1\n"
       "set border 3\nset ytics nomirror\nset xtics nomirror scale 0\n";
  g += "set xrange [-0.6:" + num(double(n_groups) - 0.4) + "]\n" + range("yrange", c.y_min, c.y_max);
  const size_t chars = static_cast<size_t>(std::max(8, c.width / std::max<int>(1, int(n_groups)) / 8));
  size_t label_lines = 1;
  g += "set xtics (";
  for (size_t i = 0; i < n_groups; ++i)
    g += (i ? ", " : "") + wrapped_quote(c.groups[i], chars, &label_lines) + " " + num(double(i));
  g += ")\n";
  // gnuplot's automatic bottom margin counts one line of tick labels: room for the wrapped group
  // names and the legend (one entry a line; none for a single series without markers).
  bool markers = false;
  for (const auto& s : c.series)
    for (size_t k = 0; k < n_groups; ++k) markers = markers || finite_at(s.reference, k);
  const size_t entries = n_series + (markers ? 1 : 0);
  if (entries > 1)
    g += "set key outside below center vertical maxcols 1 Left reverse noenhanced\n";
  else
    g += "unset key\n";
  g += "set bmargin " + std::to_string(label_lines + 2 + (entries > 1 ? entries : 0)) + "\n";
  if (c.value_labels) g += "set tmargin 4\n";  // a label above a full bar stays under the title
  if (std::isfinite(c.hline))
    g += "set arrow from graph 0, first " + num(c.hline) + " to graph 1, first " + num(c.hline) +
         " nohead lc rgb '#888888' dt 2 lw 1.5 back\n";
  std::vector<std::string> plots;
  std::vector<std::string> refs;
  for (size_t i = 0; i < n_series; ++i) {
    const auto& s = c.series[i];
    std::string bars, errs, marks;
    for (size_t k = 0; k < n_groups; ++k) {
      const double x = double(k) + (double(i) - (double(n_series) - 1) / 2) * bar_w;
      if (finite_at(s.value, k)) {
        const double e = finite_at(s.error, k) && s.error[k] > 0 ? s.error[k] : 0;
        bars += num(x) + " " + num(s.value[k]) + " " + num(s.value[k] + e) + "\n";
        if (e > 0) errs += num(x) + " " + num(s.value[k]) + " " + num(e) + "\n";
      }
      if (finite_at(s.reference, k)) marks += num(x) + " " + num(s.reference[k]) + "\n";
    }
    const std::string id = std::to_string(i), lc = " lc rgb '" + colour(i) + "'";
    if (datablock(g, "bars" + id, bars, s.label + ": x value value+error"))
      plots.push_back("$bars" + id + " using 1:2 with boxes" + lc + " title " + gnuplot_quote(s.label));
    else
      plots.push_back("NaN with boxes" + lc + " title " + gnuplot_quote(s.label));  // keeps the legend entry
    datablock(g, "err" + id, errs, s.label + ": x value error (std)");
    if (!errs.empty()) {
      // Whisker and caps as line segments: gnuplot's yerrorbars style punches a hole at the mean.
      const std::string cap = num(bar_w * 0.25), e = "$err" + id;
      const std::string style = " with vectors nohead lc rgb '#000000' lw 1.5 notitle";
      plots.push_back(e + " using 1:($2-$3):(0):(2*$3)" + style);
      plots.push_back(e + " using ($1-" + cap + "/2):($2+$3):(" + cap + "):(0)" + style);
      plots.push_back(e + " using ($1-" + cap + "/2):($2-$3):(" + cap + "):(0)" + style);
    }
    if (c.value_labels && !bars.empty())
      plots.push_back("$bars" + id + " using 1:3:(sprintf('%.1f', $2)) with labels offset 0,0.8 notitle");
    if (datablock(g, "ref" + id, marks, s.label + ": x " + c.reference_label)) refs.push_back("$ref" + id);
  }
  for (size_t r = 0; r < refs.size(); ++r)
    plots.push_back(refs[r] + " using 1:2 with points pt 7 ps 1.1 lc rgb '#B00000' " +
                    (r == 0 ? "title " + gnuplot_quote(c.reference_label) : std::string("notitle")));
  return g + plot_command(plots);
}

std::string gnuplot_script(const LineChart& c, const std::string& output) {
  std::string g = preamble(c.width, c.height, output) + labels(c.title, c.x_label, c.y_label);
  bool right = false;
  for (const auto& s : c.series) {
    check(s.x.size() == s.y.size(), "line chart '" + c.title + "': series '" + s.label + "' has " +
                                        std::to_string(s.x.size()) + " x and " + std::to_string(s.y.size()) +
                                        " y values");
    right = right || s.right_axis;
  }
  g += "set grid xtics ytics lc rgb '#dddddd' lt 1\n"
       "set key outside below center horizontal Left reverse noenhanced\n"
       "set autoscale xfix\n"
       "set style fill transparent solid 0.2 noborder\n";
  g += range("xrange", c.x_min, std::nan("")) + range("yrange", c.y_min, c.y_max);
  if (right) {
    g += "set ytics nomirror\nset y2tics\n" + range("y2range", c.y2_min, c.y2_max);
    if (!c.y2_label.empty()) g += "set y2label " + gnuplot_quote(c.y2_label) + " noenhanced\n";
  }
  for (double x : c.x_marks)
    if (std::isfinite(x))
      g += "set arrow from first " + num(x) + ", graph 0 to first " + num(x) +
           ", graph 1 nohead lc rgb '#999999' dt 3 back\n";
  std::vector<std::string> bands, lines;
  bool any = false;
  for (size_t i = 0; i < c.series.size(); ++i) {
    const auto& s = c.series[i];
    std::string rows, band;
    // A missing point breaks the line (a blank line in gnuplot's data) instead of bridging it.
    const auto gap = [](std::string& text) {
      if (!text.empty() && text.compare(text.size() - 2, 2, "\n\n") != 0) text += "\n";
    };
    for (size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) {
        gap(rows), gap(band);
        continue;
      }
      rows += num(s.x[k]) + " " + num(s.y[k]) + "\n";
      if (finite_at(s.error, k) && s.error[k] > 0)
        band += num(s.x[k]) + " " + num(s.y[k] - s.error[k]) + " " + num(s.y[k] + s.error[k]) + "\n";
      else
        gap(band);
    }
    while (rows.size() > 1 && rows.compare(rows.size() - 2, 2, "\n\n") == 0) rows.pop_back();
    while (band.size() > 1 && band.compare(band.size() - 2, 2, "\n\n") == 0) band.pop_back();
    const std::string id = std::to_string(i), lc = " lc rgb '" + colour(i) + "'";
    const std::string axes = s.right_axis ? " axes x1y2" : " axes x1y1";
    if (datablock(g, "line" + id, rows, s.label + ": x y")) {
      any = true;
      lines.push_back("$line" + id + " using 1:2" + axes + " with lines lw 2" + (s.dashed ? " dt 2" : "") + lc +
                      " title " + gnuplot_quote(s.label));
    }
    if (datablock(g, "band" + id, band, s.label + ": x y-error y+error"))
      bands.push_back("$band" + id + " using 1:2:3" + axes + " with filledcurves" + lc + " notitle");
  }
  if (!any) g += "set xrange [0:1]\n" + std::string(std::isfinite(c.y_max) ? "" : "set yrange [0:1]\n");
  bands.insert(bands.end(), lines.begin(), lines.end());  // bands under the lines
  return g + plot_command(bands);
}

void write_chart(const BarChart& chart, const std::string& png_path, const PlotOptions& options) {
  render(chart, png_path, options);
}

void write_chart(const LineChart& chart, const std::string& png_path, const PlotOptions& options) {
  render(chart, png_path, options);
}

}  // namespace cec::core
