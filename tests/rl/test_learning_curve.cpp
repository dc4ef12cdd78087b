// The PPO learning curve through gnuplot: metrics.csv read back, one success series per level, the
// return on the second axis, level changes marked; a bad metrics.csv is an input error.
#include <catch2/catch.hpp>

#include <filesystem>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/rl/learning_curve.h"
#include "cec/rl/ppo_learner.h"

namespace fs = std::filesystem;
using namespace cec;

TEST_CASE("metrics.csv columns: names, order and number format of an update", "[rl][plot]") {
  CHECK(rl::UpdateStats::csv_header() ==
        "update,frames,level,difficulty,episodes,success_rate,mean_return,mean_length,policy_loss,value_loss,"
        "entropy,approx_kl,clip_fraction,fps");
  rl::UpdateStats s;
  s.update = 3, s.frames = 12345678901, s.level = 2, s.difficulty = 1.5, s.episodes = 7;
  s.success_rate = 0.25, s.mean_return = -0.125, s.mean_length = 33.5, s.policy_loss = 1e-7;
  s.value_loss = 2.5, s.entropy = 1.0 / 3.0, s.approx_kl = 0.0625, s.clip_fraction = 0.5, s.fps = 1234.5678;
  s.env_seconds = 9;  // not a column
  // core::csv_number: 9 significant digits (1/3 -> 0.333333333), integers as integers.
  CHECK(s.csv() == "3,12345678901,2,1.5,7,0.25,-0.125,33.5,1e-07,2.5,0.333333333,0.0625,0.5,1234.5678");
  const auto v = s.values();
  REQUIRE(v.size() == rl::UpdateStats::columns());
  CHECK(v.size() == 14);
  const rl::UpdateStats back = rl::UpdateStats::from_values(v.data());
  CHECK(back.csv() == s.csv());
  CHECK(back.env_seconds == 0);
}

TEST_CASE("learning curve from metrics.csv: per-level success, return on the right axis", "[rl][plot]") {
  const auto dir = fs::temp_directory_path() / ("cec_test_curve_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<rl::UpdateStats> h;
  for (int i = 0; i < 12; ++i) {
    rl::UpdateStats s;
    s.update = i + 1, s.frames = 512 * (i + 1), s.level = i / 6, s.difficulty = 2 + i / 6;
    s.episodes = i == 0 ? 0 : 10, s.success_rate = 0.1 * (i % 6), s.mean_return = 0.5 * i;
    h.push_back(s);
  }
  std::string csv = rl::UpdateStats::csv_header() + "\n";
  for (const auto& s : h) csv += s.csv() + "\n";
  core::atomic_write_text((dir / "metrics.csv").string(), csv);
  const auto back = rl::read_metrics_csv((dir / "metrics.csv").string());
  REQUIRE(back.size() == h.size());
  CHECK(back[7].frames == 4096);
  CHECK(back[7].level == 1);
  CHECK(back[7].success_rate == Approx(0.1));

  const std::string png = (dir / "learning_curve.png").string();
  rl::plot_learning_curve(back, png, "goal_maze (symbolic)");
  const std::string b = core::read_text(png);
  REQUIRE(b.size() > 24);
  CHECK(b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  const std::string gp = core::read_text((dir / "learning_curve.gp").string());
  CHECK_THAT(gp, Catch::Contains("set title 'goal_maze (symbolic): learning curve' noenhanced"));
  CHECK_THAT(gp, Catch::Contains("title 'success %, level 0 (difficulty 2)'"));
  CHECK_THAT(gp, Catch::Contains("title 'success %, level 1 (difficulty 3)'"));
  CHECK_THAT(gp, Catch::Contains("title 'mean return'"));
  CHECK_THAT(gp, Catch::Contains("axes x1y2"));
  CHECK_THAT(gp, Catch::Contains("set arrow from first 3072, graph 0"));  // the last update of level 0
  // Window 1 (12 updates / 40): the rates themselves, in %, with a binomial band over 10 episodes.
  CHECK_THAT(gp, Catch::Contains("\n4096 10\n"));
  CHECK_THAT(gp, Catch::Contains("with filledcurves"));
  // The first update (no episode) has no success point.
  CHECK_THAT(gp, !Catch::Contains("\n512 0\n"));

  core::atomic_write_text((dir / "bad.csv").string(), rl::UpdateStats::csv_header() + "\n1,2,x\n");
  try {
    rl::read_metrics_csv((dir / "bad.csv").string());
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains((dir / "bad.csv").string() + ": line 2"));
  }
  fs::remove_all(dir);
}
