// Charts for papers, drawn by gnuplot (Debian's gnuplot-nox) with the pngcairo terminal (png when
// pngcairo is missing). Every chart of the project goes through here: a gnuplot script with the
// data inline ($name << EOD blocks) is saved next to the PNG (PATH.gp, so a researcher can restyle
// it and run `gnuplot PATH.gp`), then gnuplot renders it; the PNG is written atomically.
#pragma once
#include <string>
#include <vector>

namespace cec::core {

// Bars of `series` in each of `groups`, with error bars (std), optional reference markers (e.g.
// the paper's number) and optional value labels on top of the bars.
struct BarChart {
  struct Series {
    std::string label;
    std::vector<double> value;      // per group; NaN = no bar
    std::vector<double> error;      // per group (may be empty); NaN or <= 0 = no error bar
    std::vector<double> reference;  // per group (may be empty); NaN = no marker
  };
  std::string title, x_label, y_label;
  std::vector<std::string> groups;
  std::vector<Series> series;
  double y_min = 0, y_max = 100;  // y_max NaN: gnuplot's autoscale
  std::string reference_label = "reference";
  double hline = 0.0 / 0.0;  // a grey horizontal line at this value (e.g. ratio 1); NaN = none
  bool value_labels = false;  // print "%.1f" above each bar
  int width = 800, height = 500;
};

// Lines of (x, y) points with optional error bands (y +- error), on the left or the right y axis,
// and optional dashed vertical marks (e.g. where a curriculum changes level).
struct LineChart {
  struct Series {
    std::string label;
    std::vector<double> x, y;
    std::vector<double> error;  // per point (may be empty): a shaded band y +- error; NaN = none
    bool right_axis = false;    // plotted against the second y axis
    bool dashed = false;
  };
  std::string title, x_label, y_label, y2_label;
  std::vector<Series> series;
  double x_min = 0.0 / 0.0;  // NaN: the first point; the x axis ends at the last point
  double y_min = 0.0 / 0.0, y_max = 0.0 / 0.0, y2_min = 0.0 / 0.0, y2_max = 0.0 / 0.0;  // NaN = autoscale
  std::vector<double> x_marks;
  int width = 900, height = 500;
};

struct PlotOptions {
  // The gnuplot binary (looked up in PATH when it has no '/'); default: $CEC_GNUPLOT or "gnuplot".
  std::string gnuplot;
};

// The gnuplot script of a chart writing `output`. Texts are single-quoted ('' for a quote) and
// printed noenhanced, so underscores and carets stay as typed.
std::string gnuplot_script(const BarChart& chart, const std::string& output);
std::string gnuplot_script(const LineChart& chart, const std::string& output);

// Saves PNG_PATH minus ".png" plus ".gp" (the script) and renders PNG_PATH through gnuplot. A
// missing or failing gnuplot is a cec::Error naming the PNG and gnuplot's stderr.
void write_chart(const BarChart& chart, const std::string& png_path, const PlotOptions& options = {});
void write_chart(const LineChart& chart, const std::string& png_path, const PlotOptions& options = {});

// The path of the script saved beside a chart: "a/b.png" -> "a/b.gp".
std::string chart_script_path(const std::string& png_path);
// A text as a gnuplot single-quoted string: a'b -> 'a''b' (newlines become spaces).
std::string gnuplot_quote(const std::string& text);

}  // namespace cec::core
