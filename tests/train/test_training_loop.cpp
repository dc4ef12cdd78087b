// The one training loop (CEC's trainer and the baselines' are its subclasses), driven by a method
// of its own whose step is a counter: the rows, checkpoints and callbacks fall on the steps the
// cadence names (hand-listed below), the folder is pruned to the newest checkpoints, a resumed run
// keeps the rows up to its step, and a process that is not the lead writes nothing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "cec/core/fs.h"
#include "cec/train/checkpoint.h"
#include "cec/train/training_loop.h"
#include "train_fixtures.h"

namespace fs = std::filesystem;

namespace {

// A method whose update adds one to a counter and trains on 10 units of work.
class CountingLoop : public cec::train::TrainingLoop {
 public:
  CountingLoop(std::string dir, std::vector<int64_t> forced) : TrainingLoop(std::move(dir)), forced_(std::move(forced)) {}
  void run(const cec::train::LoopCadence& c, bool lead) { run_loop(c, lead, "count"); }
  // A checkpoint holds the step as text; resuming reads the newest one.
  bool resume() {
    const auto newest = newest_checkpoint();
    if (!newest) return false;
    resumed_at(std::stoll(cec::core::read_text(*newest)), 0.0);
    return true;
  }
  std::vector<int64_t> rows, saves, after;

 private:
  double loop_step() override {
    step_ += 1;
    return 10.0;
  }
  bool loop_forces_row(bool) override {
    for (const int64_t s : forced_)
      if (s == step_) return true;
    return false;
  }
  std::string loop_header() override { return "step,count,per_s,elapsed_s"; }
  void loop_row(cec::train::MetricsLog& log, double per_s, double elapsed_s) override {
    CHECK(per_s > 0);
    CHECK(elapsed_s >= 0);
    rows.push_back(step_);
    log.append_values(step_, {static_cast<double>(step_), per_s, elapsed_s});
  }
  void loop_save(const std::string& path) override {
    saves.push_back(step_);
    cec::core::atomic_write_text(path, std::to_string(step_));
  }
  std::string loop_progress() const override { return "count " + std::to_string(step_); }
  void loop_after_step() override { after.push_back(step_); }
  std::vector<int64_t> forced_;
};

std::vector<int64_t> steps_of_rows(const std::string& csv_path) {
  std::vector<int64_t> steps;
  const std::string text = cec::core::read_text(csv_path);
  size_t at = text.find('\n') + 1;  // after the header
  while (at < text.size()) {
    steps.push_back(std::stoll(text.substr(at, text.find(',', at) - at)));
    at = text.find('\n', at) + 1;
  }
  return steps;
}

std::vector<std::string> checkpoint_names(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_CASE("the training loop writes rows and checkpoints on the cadence's steps and prunes", "[train]") {
  const std::string dir = train_test::fresh_dir("loop_cadence");
  CountingLoop loop(dir, {5});
  // 10 steps, a row every 3 and at the end, one forced at 5, a checkpoint every 4 and at the end.
  loop.run(cec::train::LoopCadence{10, 3, 4, 2, false}, true);
  CHECK(loop.steps_done() == 10);
  CHECK(loop.rows == std::vector<int64_t>{3, 5, 6, 9, 10});
  CHECK(steps_of_rows(loop.metrics_path()) == std::vector<int64_t>{3, 5, 6, 9, 10});
  CHECK(loop.saves == std::vector<int64_t>{4, 8, 10});
  CHECK(checkpoint_names(loop.checkpoint_dir()) == std::vector<std::string>{"step_00000008.pt", "step_00000010.pt"});
  CHECK(loop.after == std::vector<int64_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  // tensorboard off: no events file
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().filename().string().rfind("events.", 0) != 0);
}

TEST_CASE("a resumed loop continues from its checkpoint and keeps the rows up to it", "[train]") {
  const std::string dir = train_test::fresh_dir("loop_resume");
  {
    CountingLoop first(dir, {});
    first.run(cec::train::LoopCadence{7, 2, 4, 0, false}, true);  // rows 2 4 6 7, checkpoints 4 7
  }
  // As after a kill between step 4's checkpoint and step 7's: the newest checkpoint is step 4's.
  fs::remove(cec::train::checkpoint_path(dir + "/checkpoints", 7));
  CountingLoop resumed(dir, {});
  REQUIRE(resumed.resume());
  CHECK(resumed.steps_done() == 4);
  resumed.run(cec::train::LoopCadence{9, 2, 4, 0, false}, true);
  CHECK(resumed.after == std::vector<int64_t>{5, 6, 7, 8, 9});
  CHECK(resumed.saves == std::vector<int64_t>{8, 9});
  // The first run's rows 6 and 7 came after the checkpoint it resumed from: dropped, then rewritten.
  CHECK(steps_of_rows(resumed.metrics_path()) == std::vector<int64_t>{2, 4, 6, 8, 9});
}

TEST_CASE("a loop that is not the lead steps and calls back but writes nothing", "[train]") {
  const std::string dir = train_test::fresh_dir("loop_follower");
  CountingLoop loop(dir, {2});
  loop.run(cec::train::LoopCadence{4, 1, 1, 0, true}, false);
  CHECK(loop.after == std::vector<int64_t>{1, 2, 3, 4});
  CHECK(loop.rows.empty());
  CHECK(loop.saves.empty());
  CHECK(fs::is_empty(dir));
}
