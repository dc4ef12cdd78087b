// Charts through gnuplot: a valid PNG of the requested size, a script holding the data, the error
// bars and the labels, and clear errors when gnuplot is missing or fails.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/plot.h"

namespace fs = std::filesystem;
using namespace cec;

namespace {

std::string temp_root(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("cec_test_plot_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

struct PngSize {
  uint32_t width = 0, height = 0;
};

// The PNG signature and the IHDR chunk (always first): width and height, big-endian.
PngSize png_size(const std::string& path) {
  const std::string b = core::read_text(path);
  REQUIRE(b.size() > 24);
  REQUIRE(b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  REQUIRE(b.compare(12, 4, "IHDR") == 0);
  const auto be32 = [&](size_t at) {
    uint32_t v = 0;
    for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

core::BarChart sample_bars() {
  core::BarChart c;
  c.title = "Goal_Maze: it's 'success'";
  c.x_label = "method";
  c.y_label = "success % (mean ± std)";
  c.groups = {"Ours (LP)", "w/o cross_episodic attention"};
  c.series = {{"cpu_scale", {65.25, 31.5}, {5.125, 0}, {70.0, std::nan("")}}, {"other", {12.5, std::nan("")}, {}, {}}};
  c.reference_label = "paper";
  c.value_labels = true;
  c.width = 640, c.height = 420;
  return c;
}

}  // namespace

TEST_CASE("gnuplot_quote doubles single quotes and flattens newlines", "[plot]") {
  CHECK(core::gnuplot_quote("a_b 'c'") == "'a_b ''c'''");
  CHECK(core::gnuplot_quote("x\ny") == "'x y'");
  CHECK(core::chart_script_path("a/b.png") == "a/b.gp");
  CHECK(core::chart_script_path("a/b") == "a/b.gp");
}

TEST_CASE("bar chart: a PNG of the requested size, its script with the data, error bars and labels", "[plot]") {
  const std::string root = temp_root("bars");
  const std::string png = root + "/bars.png";
  core::write_chart(sample_bars(), png);
  const PngSize size = png_size(png);
  CHECK(size.width == 640);
  CHECK(size.height == 420);
  CHECK_FALSE(fs::exists(png + ".tmp"));
  const std::string gp = core::read_text(root + "/bars.gp");
  // Texts quoted for gnuplot and printed as typed (noenhanced: underscores are not subscripts).
  CHECK_THAT(gp, Catch::Contains("set title 'Goal_Maze: it''s ''success''' noenhanced"));
  CHECK_THAT(gp, Catch::Contains("set ylabel 'success % (mean ± std)' noenhanced"));
  CHECK_THAT(gp, Catch::Contains("\"Ours (LP)\" 0"));
  CHECK_THAT(gp, Catch::Contains("title 'cpu_scale'"));
  CHECK_THAT(gp, Catch::Contains("title 'paper'"));
  CHECK_THAT(gp, Catch::Contains("set yrange [0:100]"));
  CHECK_THAT(gp, Catch::Contains("pngcairo"));
  CHECK_THAT(gp, Catch::Contains("set output '" + png + "'"));  // the saved script re-renders the PNG
  // Data inline: bars (x, value, value + error), error bars (x, value, std), markers, and no bar
  // (nor error bar) where the value is missing or the std is 0.
  CHECK_THAT(gp, Catch::Contains("$bars0 << EOD"));
  CHECK_THAT(gp, Catch::Contains(" 65.25 70.375\n"));
  CHECK_THAT(gp, Catch::Contains(" 65.25 5.125\n"));
  CHECK_THAT(gp, Catch::Contains(" 31.5 31.5\n"));
  CHECK_THAT(gp, !Catch::Contains(" 31.5 0\n"));
  CHECK_THAT(gp, Catch::Contains("$err0 using 1:($2-$3):(0):(2*$3) with vectors nohead"));
  CHECK_THAT(gp, Catch::Contains(" 70\n"));
  CHECK_THAT(gp, Catch::Contains(" 12.5 12.5\n"));
  CHECK_THAT(gp, !Catch::Contains("nan"));
  // A second chart over the first replaces it.
  auto c = sample_bars();
  c.width = 700;
  core::write_chart(c, png);
  CHECK(png_size(png).width == 700);
  fs::remove_all(root);
}

TEST_CASE("line chart: bands, a second axis and level marks", "[plot]") {
  const std::string root = temp_root("lines");
  core::LineChart c;
  c.title = "ppo_run";
  c.x_label = "frames";
  c.y_label = "success %";
  c.y2_label = "return";
  c.y_min = 0, c.y_max = 100;
  c.series = {{"level 0", {0, 1000, 2000}, {10, 20, 30}, {1, 2, std::nan("")}, false, false},
              {"level 1", {2000, 3000}, {5, 50}, {}, false, false},
              {"return", {0, 1000, 2000, 3000}, {0.1, std::nan(""), 0.3, 0.4}, {}, true, true}};
  c.x_marks = {2000};
  c.width = 800, c.height = 450;
  core::write_chart(c, root + "/curve.png");
  const PngSize size = png_size(root + "/curve.png");
  CHECK(size.width == 800);
  CHECK(size.height == 450);
  const std::string gp = core::read_text(root + "/curve.gp");
  CHECK_THAT(gp, Catch::Contains("1000 20\n"));
  CHECK_THAT(gp, Catch::Contains("1000 18 22\n"));  // band y +- error
  CHECK_THAT(gp, Catch::Contains("with filledcurves"));
  CHECK_THAT(gp, Catch::Contains("axes x1y2"));
  CHECK_THAT(gp, Catch::Contains("set y2label 'return' noenhanced"));
  CHECK_THAT(gp, Catch::Contains("set arrow from first 2000, graph 0"));
  CHECK_THAT(gp, Catch::Contains("title 'level 1'"));
  CHECK_THAT(gp, !Catch::Contains("nan"));
  fs::remove_all(root);
}

TEST_CASE("a missing or failing gnuplot is an error naming the PNG, the old PNG stays", "[plot]") {
  const std::string root = temp_root("missing");
  const std::string png = root + "/bars.png";
  core::PlotOptions missing;
  missing.gnuplot = root + "/no/gnuplot";
  const std::string e = error_of([&] { core::write_chart(sample_bars(), png, missing); });
  CHECK_THAT(e, Catch::Contains(png + ": gnuplot failed"));
  CHECK_THAT(e, Catch::Contains("cannot run '" + root + "/no/gnuplot'"));
  CHECK_THAT(e, Catch::Contains("gnuplot-nox"));
  CHECK_FALSE(fs::exists(png));
  CHECK_FALSE(fs::exists(png + ".tmp"));

  // gnuplot looked up in an empty PATH.
  fs::create_directories(root + "/empty");
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", (root + "/empty").c_str(), 1);
  const std::string e2 = error_of([&] { core::write_chart(sample_bars(), png); });
  ::setenv("PATH", path.c_str(), 1);
  CHECK_THAT(e2, Catch::Contains(png + ": gnuplot failed"));
  CHECK_THAT(e2, Catch::Contains("cannot run 'gnuplot'"));

  // A gnuplot that fails (here `false`, exit 1) keeps the chart written before.
  core::write_chart(sample_bars(), png);
  const std::string before = core::read_text(png);
  core::PlotOptions failing;
  failing.gnuplot = "false";
  CHECK_THAT(error_of([&] { core::write_chart(sample_bars(), png, failing); }),
             Catch::Contains(png + ": gnuplot failed (false, exit 1)"));
  CHECK(core::read_text(png) == before);

  // gnuplot's own message is in the error: a bad range from the caller.
  auto bad = sample_bars();
  bad.y_min = 100, bad.y_max = 100;
  CHECK_THAT(error_of([&] { core::write_chart(bad, png); }),
             Catch::Contains(png + ": gnuplot failed") && Catch::Contains("empty y range") &&
                 Catch::Contains("[script: " + root + "/bars.gp]"));
  fs::remove_all(root);
}
