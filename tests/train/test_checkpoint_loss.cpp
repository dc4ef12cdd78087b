// `cec checkpoint loss` as a user runs it: the loss of a trained run's checkpoints on its held-out
// episodes equals the val_loss the trainer wrote at those steps (a second code path: the
// trainer's validation), other data through --data, and bad input refused naming what is wrong.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <vector>

#include "cec/core/fs.h"
#include "cli_run.h"
#include "maze_store_fixture.h"
#include "train_fixtures.h"

namespace checkpoint_loss_test {

const char* kConfig = R"(name: run
source: loader
policy:
  observations: [{key: symbolic, shape: [4, 9, 9], dtype: uint8}]
  encoder: symbolic
  symbolic: {channels: [4], out_dim: 16}
  prev_action: {dim: 4}
  txl: {hidden: 16, layers: 1, heads: 2, context_len: 8, memory_size: 16}
  head: categorical
  categorical: {n_actions: 7, hidden: 16}
data:
  curriculum:
    name: hand
    levels:
      - {name: two rooms, sources: [store], task: goal_maze, difficulties: [2], order: stage}
  loader: {chunk_len: 8, batch_size: 2, c_min: 2, c_max: 2, holdout: 0.25, threads: 0}
train: {steps: 6, seed: 3, lr: 3.0e-3, log_every: 3, checkpoint_every: 3, validate_every: 3, validate_batches: 2}
)";

// The JSON lines of the command's output, parsed (a line that is not valid JSON fails).
std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  for (std::string l; std::getline(in, l);)
    if (!l.empty() && l[0] == '{') lines.push_back(nlohmann::json::parse(l));
  return lines;
}

// metrics.csv's val_loss (last column) at `step`.
double metrics_val_loss(const std::string& csv, int64_t step) {
  std::istringstream in(csv);
  for (std::string l; std::getline(in, l);)
    if (l.rfind(std::to_string(step) + ",", 0) == 0) return std::stod(l.substr(l.rfind(',') + 1));
  FAIL("no metrics.csv row for step " << step);
  return 0;
}

}  // namespace checkpoint_loss_test

TEST_CASE("cec checkpoint loss: held-out loss equals the trainer's val_loss, other data, bad input", "[cli]") {
  using namespace checkpoint_loss_test;
  const std::string root = train_test::fresh_dir("checkpoint_loss");
  cec::test::write_maze_store(root + "/store");
  std::ofstream(root + "/train.yaml") << kConfig;
  const auto trained = cec::test::cec_cli("train " + root + "/train.yaml runs_dir=" + root +
                                          " data.curriculum.data_dir=" + root);
  INFO(trained.output);
  REQUIRE(trained.code == 0);
  const std::string run = root + "/run";
  const std::string csv = cec::core::read_text(run + "/metrics.csv");

  // Every checkpoint (steps 3 and 6), at the trainer's validate_batches: its val_loss to the 9
  // digits metrics.csv prints.
  const auto all = cec::test::cec_cli("checkpoint loss " + run + " --batches 2");
  INFO(all.output);
  REQUIRE(all.code == 0);
  const auto lines = json_lines(all.output);
  REQUIRE(lines.size() == 2);
  for (const auto& [line, step] : {std::pair{lines[0], 3}, std::pair{lines[1], 6}}) {
    CHECK(line.at("step").get<int64_t>() == step);
    CHECK(line.at("held_out").get<bool>());
    CHECK(line.at("cross_episodic").get<bool>());
    CHECK(line.at("nll").get<double>() == Approx(metrics_val_loss(csv, step)).epsilon(1e-7));
    CHECK(line.at("valid_steps").get<int64_t>() > 0);
  }
  // Training moved the loss: the two checkpoints differ.
  CHECK(lines[0].at("nll").get<double>() != lines[1].at("nll").get<double>());

  // Other data: all 12 episodes (no holdout) instead of the quarter held out, one checkpoint.
  std::ofstream(root + "/all.yaml") << "loader: {holdout: 0}\n";
  const auto other = cec::test::cec_cli("checkpoint loss " + run + " --data " + root + "/all.yaml --checkpoint 6 --batches 2");
  INFO(other.output);
  REQUIRE(other.code == 0);
  const auto other_lines = json_lines(other.output);
  REQUIRE(other_lines.size() == 1);
  CHECK_FALSE(other_lines[0].at("held_out").get<bool>());
  CHECK(other_lines[0].at("nll").get<double>() != lines[1].at("nll").get<double>());

  // Bad input names what is wrong.
  const auto no_run = cec::test::cec_cli("checkpoint loss " + root + "/missing");
  CHECK(no_run.code == 2);
  CHECK_THAT(no_run.output, Catch::Contains("config.yaml"));
  const auto no_step = cec::test::cec_cli("checkpoint loss " + run + " --checkpoint 5");
  CHECK(no_step.code == 2);
  CHECK_THAT(no_step.output, Catch::Contains("step_5.pt"));
  std::ofstream(root + "/bad.yaml") << "batch_size: 3\n";
  const auto bad_data = cec::test::cec_cli("checkpoint loss " + run + " --data " + root + "/bad.yaml");
  CHECK(bad_data.code == 2);
  CHECK_THAT(bad_data.output, Catch::Contains("bad.yaml") && Catch::Contains("curriculum"));
  const auto zero = cec::test::cec_cli("checkpoint loss " + run + " --batches 0");
  CHECK(zero.code == 2);
  CHECK_THAT(zero.output, Catch::Contains("--batches"));
}
