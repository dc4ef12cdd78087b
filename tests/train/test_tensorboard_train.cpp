// `cec train` writes TensorBoard scalars beside metrics.csv: read back by the tests' independent
// reader (tfevents_reader.h), the train/* scalars equal the csv's columns row by row, also across
// a resume from an older checkpoint; `tensorboard=false` writes no events file.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "cec/core/fs.h"
#include "cec/train/checkpoint.h"
#include "cec/train/metrics_log.h"
#include "cli_run.h"
#include "tfevents_reader.h"
#include "train_fixtures.h"

namespace {

using cec::test::cec_cli;
using cec::test::Run;

// Column `name` of metrics.csv as (step, value); empty fields are left out.
std::vector<std::pair<int64_t, double>> csv_column(const std::string& path, const std::string& name) {
  std::istringstream in(cec::core::read_text(path));
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  int col = -1;
  for (int i = 0; std::getline(header, cell, ','); ++i)
    if (cell == name) col = i;
  REQUIRE(col > 0);
  std::vector<std::pair<int64_t, double>> out;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::vector<std::string> cells;
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    if (static_cast<int>(cells.size()) > col && !cells[col].empty())
      out.emplace_back(std::stoll(cells[0]), std::stod(cells[col]));
  }
  return out;
}

// The csv's doubles (core::csv_number, %.9g) and the events' floats agree to float precision.
void check_same(const std::vector<std::pair<int64_t, float>>& events,
                const std::vector<std::pair<int64_t, double>>& csv, double epsilon = 1e-6) {
  REQUIRE(events.size() == csv.size());
  for (size_t i = 0; i < csv.size(); ++i) {
    INFO("row " << i << " step " << csv[i].first);
    CHECK(events[i].first == csv[i].first);
    CHECK(events[i].second == Approx(static_cast<float>(csv[i].second)).epsilon(epsilon).margin(1e-30));
  }
}

}  // namespace

TEST_CASE("cec train writes TensorBoard scalars equal to metrics.csv, across a resume", "[tensorboard][cli]") {
  const std::string runs = train_test::fresh_dir("tensorboard_runs");
  const std::string base = "train scripts/configs/train_synthetic.yaml runs_dir=" + runs +
                           " name=x train.log_every=5 train.checkpoint_every=10";
  const Run first = cec_cli(base + " train.steps=20");
  INFO(first.output);
  REQUIRE(first.code == 0);
  const std::string dir = runs + "/x";
  auto files = cec::test::tfevents_files(dir);
  REQUIRE(files.size() == 1);
  const auto events = cec::test::read_tfevents(files[0]);
  REQUIRE(events.size() >= 2);
  CHECK(events[0].file_version == "brain.Event:2");
  const auto loss = cec::test::tfevents_scalars(files, "train/loss");
  REQUIRE(loss.size() == 4);  // steps 5, 10, 15, 20
  check_same(loss, csv_column(dir + "/metrics.csv", "loss"));
  for (const char* col : {"lr", "grad_norm", "tokens_per_s"}) {
    INFO(col);
    check_same(cec::test::tfevents_scalars(files, std::string("train/") + col), csv_column(dir + "/metrics.csv", col),
               1e-6);
  }

  // A kill after step 20 but before its checkpoint, as far as the run folder tells: the resume
  // starts at step 10, metrics.csv drops rows 15 and 20, and a second events file tells
  // TensorBoard to drop them as well.
  std::filesystem::remove(cec::train::checkpoint_path(dir + "/checkpoints", 20));
  const Run resumed = cec_cli(base + " train.steps=25 --resume");
  INFO(resumed.output);
  REQUIRE(resumed.code == 0);
  files = cec::test::tfevents_files(dir);
  REQUIRE(files.size() == 2);
  const auto second = cec::test::read_tfevents(files[1]);
  REQUIRE(second.size() >= 2);
  CHECK(second[1].session_status == 1);
  CHECK(second[1].step == 11);
  const auto csv_loss = csv_column(dir + "/metrics.csv", "loss");
  REQUIRE(csv_loss.size() == 5);  // 5, 10 kept; 15, 20, 25 trained again
  check_same(cec::test::tfevents_view(files, "train/loss"), csv_loss);
  CHECK(cec::test::tfevents_scalars(files, "train/loss").size() == 4 + 3);
}

TEST_CASE("cec train with tensorboard=false writes no events file", "[tensorboard][cli]") {
  const std::string runs = train_test::fresh_dir("tensorboard_off");
  const Run off = cec_cli("train scripts/configs/train_synthetic.yaml train.steps=20 runs_dir=" + runs +
                          " name=x tensorboard=false");
  INFO(off.output);
  REQUIRE(off.code == 0);
  CHECK(cec::core::file_exists(runs + "/x/metrics.csv"));
  CHECK(cec::test::tfevents_files(runs + "/x").empty());
  CHECK_THAT(cec::core::read_text(runs + "/x/config.yaml"), Catch::Contains("tensorboard: false"));
}

TEST_CASE("MetricsLog with TensorBoard: train/val_loss only where the row has one", "[tensorboard]") {
  const std::string dir = train_test::fresh_dir("tensorboard_metrics_log");
  {
    cec::train::MetricsLog log(dir + "/metrics.csv", -1);
    log.add_tensorboard(dir);
    log.append({10, 1.5, 1e-4, 0.25, 1000, 1.0});
    log.append({20, 1.25, 2e-4, 0.5, 2000, 2.0, 1.75});
  }
  const auto files = cec::test::tfevents_files(dir);
  REQUIRE(files.size() == 1);
  const auto val = cec::test::tfevents_scalars(files, "train/val_loss");
  REQUIRE(val.size() == 1);
  CHECK(val[0] == std::pair<int64_t, float>{20, 1.75f});
  CHECK(cec::test::tfevents_scalars(files, "train/loss") ==
        std::vector<std::pair<int64_t, float>>{{10, 1.5f}, {20, 1.25f}});
  CHECK(cec::test::tfevents_scalars(files, "train/tokens_per_s").back().second == 2000.0f);
  check_same(cec::test::tfevents_scalars(files, "train/val_loss"), csv_column(dir + "/metrics.csv", "val_loss"));
}
