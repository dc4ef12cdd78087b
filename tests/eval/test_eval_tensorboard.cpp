// `cec eval` writes TensorBoard scalars beside summary.json at the checkpoint's step: eval/success
// and eval/plain_success equal the summary's means, eval/success_level_<k> the success rate of
// the level's episodes in episodes.csv; tensorboard=false writes no events file.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "cec/core/fs.h"
#include "cec/train/checkpoint.h"
#include "cli_run.h"
#include "hand_run.h"
#include "models/cec_policy.h"
#include "tfevents_reader.h"

using namespace cec;
namespace fs = std::filesystem;

using test::json_number;

TEST_CASE("cec eval writes eval/* TensorBoard scalars at the checkpoint's step", "[tensorboard][cli]") {
  const std::string root = std::string(CEC_BINARY_DIR) + "/test_tmp/eval/tensorboard";
  fs::remove_all(root);
  const std::string run = root + "/hand";
  test::write_hand_checkpoint(run, 40, 3);
  // Fixed sequencing: two episodes at difficulty 1, then the test level 2: levels 0 and 1.
  std::ofstream(root + "/eval.yaml") << "name: ev\nruns_dir: " << root
                                     << "\npolicy: trained\nlabel: hand\n"
                                        "env: {task: goal_maze, observation: symbolic, symbolic_size: 9, "
                                        "difficulty: 2, horizon: 30}\n"
                                        "eval: {runs: 3, batch: 3, threads: 1, seed: 3, "
                                        "sequencing: {mode: fixed, levels: [1], fixed_episodes: 2, test_episodes: 4}}\n";
  const auto r = test::cec_cli("eval " + root + "/eval.yaml --checkpoint " + run);
  INFO(r.output);
  REQUIRE(r.code == 0);
  const std::string out = root + "/ev";
  const auto files = test::tfevents_files(out);
  REQUIRE(files.size() == 1);
  const std::string summary = core::read_text(out + "/summary.json");
  const auto success = test::tfevents_scalars(files, "eval/success");
  const auto plain = test::tfevents_scalars(files, "eval/plain_success");
  REQUIRE(success.size() == 1);
  REQUIRE(plain.size() == 1);
  CHECK(success[0].first == 40);
  CHECK(success[0].second == Approx(json_number(summary, "success_mean")).margin(1e-6));
  CHECK(plain[0].second == Approx(json_number(summary, "plain_success_mean")).margin(1e-6));

  // Per level from episodes.csv: run,level,difficulty,episode,test,return,success,length.
  std::map<int, std::pair<int, int>> levels;
  std::istringstream csv(core::read_text(out + "/episodes.csv"));
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    std::vector<std::string> c;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) c.push_back(cell);
    REQUIRE(c.size() == 8);
    auto& n = levels[std::stoi(c[1])];
    n.first += std::stoi(c[6]) != 0;
    n.second += 1;
  }
  REQUIRE(levels.size() == 2);
  for (const auto& [level, n] : levels) {
    const auto v = test::tfevents_scalars(files, "eval/success_level_" + std::to_string(level));
    REQUIRE(v.size() == 1);
    CHECK(v[0].first == 40);
    CHECK(v[0].second == static_cast<float>(static_cast<double>(n.first) / n.second));
  }

  fs::remove_all(out);
  const auto off = test::cec_cli("eval " + root + "/eval.yaml --checkpoint " + run + " tensorboard=false");
  INFO(off.output);
  REQUIRE(off.code == 0);
  CHECK(core::file_exists(out + "/summary.json"));
  CHECK(test::tfevents_files(out).empty());
}
