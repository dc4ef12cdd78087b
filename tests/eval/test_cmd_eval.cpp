// `cec eval --all-checkpoints` on a hand-made run folder (a config.yaml and three checkpoints of
// a tiny maze policy with different weights): every checkpoint is evaluated into step_<N>/, the
// table lists them, and the result is the one with the best plain success (robomimic's rule),
// checked against the per-step summaries; best_checkpoint's rule on hand-made results.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>

#include "cec/core/csv.h"
#include "cec/core/fs.h"
#include "cec/eval/eval_run.h"
#include "cec/train/checkpoint.h"
#include "cli_run.h"
#include "hand_run.h"
#include "models/cec_policy.h"

using namespace cec;
namespace fs = std::filesystem;

using test::json_number;

TEST_CASE("best_checkpoint: the highest plain success, the earliest of equals") {
  auto r = [](double plain, double window) {
    eval::MethodResult m;
    m.plain = {plain, 0.1};
    m.score = {window, 0.1};
    return m;
  };
  CHECK(eval::best_checkpoint({r(0.2, 0.9), r(0.6, 0.1), r(0.4, 0.95)}) == 1);  // plain, not the window
  CHECK(eval::best_checkpoint({r(0.5, 0), r(0.5, 0), r(0.3, 0)}) == 0);
  CHECK(eval::best_checkpoint({r(0.0, 0)}) == 0);
}

TEST_CASE("cec eval --all-checkpoints evaluates every checkpoint and reports the best", "[cli]") {
  const std::string root = std::string(CEC_BINARY_DIR) + "/test_cmd_eval";
  fs::remove_all(root);
  const std::string run = root + "/hand";
  for (int64_t step : {10, 20, 30}) test::write_hand_checkpoint(run, step, static_cast<uint64_t>(step));
  std::ofstream(root + "/eval.yaml") << "name: sweep\nruns_dir: " << root
                                     << "\npolicy: cec\nlabel: hand\n"
                                        "env: {task: goal_maze, observation: symbolic, symbolic_size: 9, "
                                        "difficulty: 1, horizon: 30}\n"
                                        "eval: {runs: 4, batch: 4, threads: 1, seed: 3, "
                                        "sequencing: {mode: none, test_episodes: 6}}\n";
  const auto r = test::cec_cli("eval " + root + "/eval.yaml --checkpoint " + run + " --all-checkpoints");
  INFO(r.output);
  REQUIRE(r.code == 0);
  std::vector<double> plain;
  for (int step : {10, 20, 30}) {
    const std::string s = core::read_text(root + "/sweep/step_" + std::to_string(step) + "/summary.json");
    plain.push_back(json_number(s, "plain_success_mean"));
    CHECK_THAT(r.output, Catch::Contains("hand @ step " + std::to_string(step)));
  }
  const size_t best = static_cast<size_t>(std::max_element(plain.begin(), plain.end()) - plain.begin());
  const std::string summary = core::read_text(root + "/sweep/summary.json");
  CHECK(json_number(summary, "selected_step") == 10.0 * (best + 1));
  CHECK(json_number(summary, "plain_success_mean") == Approx(plain[best]));
  CHECK(json_number(summary, "checkpoints_evaluated") == 3);
  CHECK_THAT(r.output, Catch::Contains("max over 3 checkpoints: step " + std::to_string(10 * (best + 1))));
  const std::string csv = core::read_text(root + "/sweep/checkpoints.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 4);
  // Each row's plain success in the metrics CSVs' one number format (core::csv_number, %.9g):
  // the step's summary value to 9 significant digits.
  for (size_t i = 0; i < plain.size(); ++i) {
    const std::string row_start = "\n" + std::to_string(10 * (i + 1)) + ",";
    const size_t at = csv.find(row_start);
    REQUIRE(at != std::string::npos);
    const std::string row = csv.substr(at + 1, csv.find('\n', at + 1) - at - 1);
    CHECK_THAT(row, Catch::EndsWith(core::csv_number(plain[i]) + "," +
                                    core::csv_number(json_number(core::read_text(root + "/sweep/step_" +
                                                                                 std::to_string(10 * (i + 1)) +
                                                                                 "/summary.json"),
                                                                 "plain_success_std"))));
  }

  // The same sweep again resumes: every step is reused, the files are the same. A checkpoint whose
  // file changed is evaluated again (alone); so is every step with --fresh or another config.
  auto reused = [](const std::string& output, int step) {
    return output.find("reusing " + std::string(CEC_BINARY_DIR) + "/test_cmd_eval/sweep/step_" +
                       std::to_string(step)) != std::string::npos;
  };
  const std::string cmd = "eval " + root + "/eval.yaml --checkpoint " + run + " --all-checkpoints";
  const auto again = test::cec_cli(cmd);
  INFO(again.output);
  REQUIRE(again.code == 0);
  for (int step : {10, 20, 30}) CHECK(reused(again.output, step));
  CHECK(core::read_text(root + "/sweep/checkpoints.csv") == csv);
  CHECK(core::read_text(root + "/sweep/summary.json") == summary);
  const fs::path file20 = run + "/checkpoints/step_00000020.pt";
  fs::last_write_time(file20, fs::last_write_time(file20) + std::chrono::seconds(5));
  const auto touched = test::cec_cli(cmd);
  REQUIRE(touched.code == 0);
  CHECK(reused(touched.output, 10));
  CHECK_FALSE(reused(touched.output, 20));
  CHECK(reused(touched.output, 30));
  const auto fresh = test::cec_cli(cmd + " --fresh");
  REQUIRE(fresh.code == 0);
  for (int step : {10, 20, 30}) CHECK_FALSE(reused(fresh.output, step));
  CHECK(core::read_text(root + "/sweep/checkpoints.csv") == csv);  // evaluated again: the same numbers
  const auto other = test::cec_cli(cmd + " eval.seed=4");
  REQUIRE(other.code == 0);
  for (int step : {10, 20, 30}) CHECK_FALSE(reused(other.output, step));
  const auto back = test::cec_cli(cmd);  // the seed-3 evaluation was replaced, not kept beside it
  for (int step : {10, 20, 30}) CHECK_FALSE(reused(back.output, step));
  CHECK(core::read_text(root + "/sweep/checkpoints.csv") == csv);
  // --fresh with another seed replaces the record too: the seed-3 run after it is not a reuse.
  REQUIRE(test::cec_cli(cmd + " --fresh eval.seed=4").code == 0);
  const auto after_fresh = test::cec_cli(cmd);
  for (int step : {10, 20, 30}) CHECK_FALSE(reused(after_fresh.output, step));
  CHECK(core::read_text(root + "/sweep/checkpoints.csv") == csv);
  // The newest checkpoint alone resumes the same way.
  const std::string newest = "eval " + root + "/eval.yaml --checkpoint " + run + " name=newest";
  REQUIRE(test::cec_cli(newest).code == 0);
  const auto newest_again = test::cec_cli(newest);
  REQUIRE(newest_again.code == 0);
  CHECK_THAT(newest_again.output, Catch::Contains("reusing " + root + "/newest"));
  CHECK(json_number(core::read_text(root + "/newest/summary.json"), "plain_success_mean") == Approx(plain[2]));
  // This config says `policy: cec`, the former name of `policy: trained`: read as it, recorded by
  // the new name, and an evaluation recorded under the former name (before the rename) is reused.
  const std::string marker = root + "/newest/evaluated.yaml";
  std::string recorded = core::read_text(marker);
  const std::string now = "\n  policy: trained\n", before = "\n  policy: cec\n";
  REQUIRE(recorded.find(now) != std::string::npos);
  recorded.replace(recorded.find(now), now.size(), before);
  core::atomic_write_text(marker, recorded);
  const auto migrated = test::cec_cli(newest);
  REQUIRE(migrated.code == 0);
  CHECK_THAT(migrated.output, Catch::Contains("reusing " + root + "/newest"));

  // A checkpoint file (not a run folder) cannot be swept; a PPO policy has no checkpoints.
  const auto bad = test::cec_cli("eval " + root + "/eval.yaml --checkpoint " + run +
                                 "/checkpoints/step_00000010.pt --all-checkpoints");
  CHECK(bad.code != 0);
  CHECK_THAT(bad.output, Catch::Contains("a training run folder"));
  const auto ppo = test::cec_cli("eval " + root + "/eval.yaml --checkpoint " + run + " --all-checkpoints policy=ppo");
  CHECK(ppo.code != 0);
  CHECK_THAT(ppo.output, Catch::Contains("checkpoints"));
}
