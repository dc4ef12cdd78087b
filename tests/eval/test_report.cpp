// Reports: the markdown table's rows and a bar chart (gnuplot) that decodes as an image.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>

#include "cec/core/fs.h"
#include "cec/eval/report.h"

TEST_CASE("markdown table has one row per method with percentages, the paper's rule and sources") {
  std::vector<cec::eval::MethodResult> rows{{"Ours (LP)", {0.652, 0.05}, 20, "runs/qs/cec_lp", {0.31, 0.025}},
                                            {"Old row", {0.4, 0.1}, 20, "runs/qs/x"},
                                            {"RL oracle", {0.9, 0.1}, 20, "runs/qs/ppo", {0.55, 0.05}, false}};
  const std::string t = cec::eval::markdown_table(rows);
  // In-context methods: the paper's score is the sliding-window maximum.
  REQUIRE_THAT(t, Catch::Contains("| Ours (LP) | 65.2 ± 5.0 | window | 65.2 ± 5.0 | 31.0 ± 2.5 | 20 | runs/qs/cec_lp |"));
  // Without a plain rate the window score is all there is.
  REQUIRE_THAT(t, Catch::Contains("| Old row | 40.0 ± 10.0 | window | 40.0 ± 10.0 | - | 20 | runs/qs/x |"));
  // Oracles and baselines: the plain success rate.
  REQUIRE_THAT(t, Catch::Contains("| RL oracle | 55.0 ± 5.0 | plain | 90.0 ± 10.0 | 55.0 ± 5.0 | 20 | runs/qs/ppo |"));
}

TEST_CASE("bar chart is a readable PNG, its gnuplot script holds the scores and std error bars") {
  const auto dir = std::filesystem::temp_directory_path() / "cec_test_report";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bars.png").string();
  cec::eval::write_bar_chart({{"full", {1.0, 0.0}, 1, ""}, {"half_way", {0.5, 0.125}, 1, ""}}, "t", path);
  const cv::Mat img = cv::imread(path);
  REQUIRE(!img.empty());
  CHECK(img.cols == 640);
  CHECK(img.rows == 480);
  const std::string gp = cec::core::read_text((dir / "bars.gp").string());
  // Scores in percent: (x, mean, mean + std) per bar, the whisker (x, mean, std) where std > 0.
  CHECK_THAT(gp, Catch::Contains(" 100 100\n"));
  CHECK_THAT(gp, Catch::Contains(" 50 62.5\n"));
  CHECK_THAT(gp, Catch::Contains(" 50 12.5\n"));
  CHECK_THAT(gp, Catch::Contains("\"half_way\" 1"));
  CHECK_THAT(gp, Catch::Contains("set yrange [0:100]"));
  std::filesystem::remove_all(dir);
}
