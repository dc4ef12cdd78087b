// The evaluator on Lift: a scripted better operator as an EvalPolicy scores 100% with early stops,
// an idle policy 0%, the video of run 0 holds one frame per state of its recorded episodes, and
// summary.json names the setting and the plain rule (robomimic's protocol for every policy).
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <filesystem>
#include <opencv2/videoio.hpp>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/eval/eval_run.h"
#include "cec/eval/summary.h"
#include "cec/eval/evaluator.h"
#include "envs/manip/demonstrator.h"
#include "envs/manip/manip_task_env.h"
#include "envs/video.h"
#include "test_paths.h"

using namespace cec;
namespace manip = cec::envs::manip;

namespace {

// Drives each run's env with a scripted operator through its privileged state (the test needs a
// policy that solves the task; the evaluator only sees its [R, 7] actions).
class OperatorPolicy : public eval::EvalPolicy {
 public:
  explicit OperatorPolicy(std::vector<manip::ManipTaskEnv*>* envs) : envs_(envs) {}
  void begin(int64_t runs, int64_t first_run) override {
    first_run_ = first_run;
    demos_.clear();
    for (int64_t r = 0; r < runs; ++r)
      demos_.emplace_back(manip::operator_by_name("better_operator_1"), static_cast<uint64_t>(first_run + r));
  }
  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& start_r) override {
    const int64_t runs = static_cast<int64_t>(demos_.size());
    CHECK(obs_r.at("object").sizes() == torch::IntArrayRef({runs, 10}));
    auto out = torch::zeros({runs, 7});
    for (int64_t r = 0; r < runs; ++r) {
      manip::ManipEnv& env = (*envs_)[first_run_ + r]->manip();
      if (start_r[r].item<bool>()) demos_[r].reset(env);
      const manip::Action a = demos_[r].act(env);
      for (int i = 0; i < 7; ++i) out[r][i] = a[i];
    }
    return out;
  }
  std::string name() const override { return "better_operator_1"; }

 private:
  std::vector<manip::ManipTaskEnv*>* envs_;
  std::vector<manip::Demonstrator> demos_;
  int64_t first_run_ = 0;
};

class ConstantPolicy : public eval::EvalPolicy {
 public:
  explicit ConstantPolicy(torch::Tensor a) : a_(std::move(a)) {}
  void begin(int64_t runs, int64_t) override { runs_ = runs; }
  torch::Tensor act(const std::map<std::string, torch::Tensor>&, const torch::Tensor&) override {
    return a_.expand({runs_, a_.size(-1)}).contiguous();
  }
  std::string name() const override { return "constant"; }

 private:
  torch::Tensor a_;
  int64_t runs_ = 0;
};

eval::EvaluatorOptions protocol(int runs, int batch, int episodes) {
  eval::EvaluatorOptions o;
  o.runs = runs;
  o.batch = batch;
  o.sequencing.test_episodes = episodes;
  return o;
}

}  // namespace

TEST_CASE("manip evaluation: an operator policy solves Lift in every episode, stopping early", "[manip]") {
  std::vector<manip::ManipTaskEnv*> envs(3, nullptr);
  auto make = [&](int run) {
    auto e = std::make_unique<manip::ManipTaskEnv>(manip::ManipEnvOptions{});
    envs[run] = e.get();
    return std::unique_ptr<envs::Env>(std::move(e));
  };
  OperatorPolicy policy(&envs);
  const auto result = eval::evaluate(make, policy, protocol(3, 2, 2), 0.0);
  REQUIRE(result.episodes.size() == 6);
  for (const auto& e : result.episodes) {
    CHECK(e.success);
    CHECK(e.length < 100);  // stopped at success, far before the 500-step horizon
    CHECK(e.ret == 1.0);    // sparse reward on the solving step only
  }
  CHECK(result.plain.mean == 1.0);
  CHECK(result.plain.std == 0.0);
}

TEST_CASE("manip evaluation: policy actions of the wrong shape are refused with the spec", "[manip]") {
  auto make = [](int) { return std::make_unique<manip::ManipTaskEnv>(manip::ManipEnvOptions{}); };
  ConstantPolicy six(torch::zeros({1, 6}));
  REQUIRE_THROWS_AS(eval::evaluate(make, six, protocol(1, 1, 1), 0.0), cec::InputError);
  try {
    eval::evaluate(make, six, protocol(1, 1, 1), 0.0);
  } catch (const cec::InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("floating [1, 7]") && Catch::Contains("7 finite floats in [-1, 1]") &&
                             Catch::Contains("[1, 6]"));
  }
}

TEST_CASE("manip evaluation: cec eval's video of run 0 has one frame per state of its first episodes", "[manip]") {
  const std::string dir = std::string(CEC_BINARY_DIR) + "/test_manip_eval";
  std::filesystem::remove_all(dir);
  eval::EvalConfig c;
  c.name = "idle";
  c.suite = eval::Suite::kManip;
  c.manip.horizon = 6;
  c.eval = protocol(2, 2, 3);
  c.video = dir + "/run0.avi";
  c.video_size = 64;
  c.video_episodes = 2;
  // Lifting straight up with the gripper open never solves Lift: every episode runs the horizon.
  ConstantPolicy up(torch::tensor({0.f, 0.f, 1.f, 0.f, 0.f, 0.f, -1.f}).view({1, 7}));
  const auto row = eval::run_evaluation(c, up, "constant", dir);
  CHECK(row.plain.mean == 0.0);
  cv::VideoCapture cap(c.video);
  REQUIRE(cap.isOpened());
  // Each recorded episode: its first observation and the state after each of its 6 steps.
  CHECK(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)) == 2 * 7);
  CHECK(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)) == 64);
  CHECK(std::filesystem::exists(dir + "/summary.json"));
  c.video = dir + "/run0.gif";
  CHECK_THROWS_AS(eval::run_evaluation(c, up, "constant", dir), cec::InputError);
  c.video = "";
  c.eval.sequencing.mode = eval::SequencingMode::kFixed;
  CHECK_THROWS_AS(eval::run_evaluation(c, up, "constant", dir), cec::InputError);  // no levels on Lift
}

TEST_CASE("video writer: frames are letterboxed into the fixed size, mp4 and avi", "[manip]") {
  const std::string dir = std::string(CEC_BINARY_DIR) + "/test_video_writer";
  std::filesystem::create_directories(dir);
  for (const std::string ext : {".mp4", ".avi"}) {
    const std::string path = dir + "/v" + ext;
    {
      envs::VideoWriter w(path, 32, 16, 10);
      envs::Frame red{8, 8, std::vector<uint8_t>(8 * 8 * 3, 0)};
      for (size_t i = 0; i < red.rgb.size(); i += 3) red.rgb[i] = 255;
      for (int k = 0; k < 5; ++k) w.write(red);
      CHECK(w.frames() == 5);
    }
    cv::VideoCapture cap(path);
    REQUIRE(cap.isOpened());
    CHECK(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)) == 5);
    cv::Mat f;
    REQUIRE(cap.read(f));
    REQUIRE(f.cols == 32);
    REQUIRE(f.rows == 16);
    // 8x8 scaled to 16x16 and centred: red (BGR) in the middle, black at the sides.
    const cv::Vec3b mid = f.at<cv::Vec3b>(8, 16), side = f.at<cv::Vec3b>(8, 2);
    CHECK(mid[2] > 180);
    CHECK(mid[0] < 80);
    CHECK(side[2] < 60);
  }
  CHECK_THROWS_AS(envs::VideoWriter(dir + "/v.gif", 32, 16, 10), cec::InputError);
}

TEST_CASE("manip evaluation: summary.json has the setting and the paper's rule is plain for every policy", "[manip]") {
  const std::string dir = std::string(CEC_BINARY_DIR) + "/test_manip_eval_rule";
  std::filesystem::remove_all(dir);
  eval::EvalConfig c;
  c.name = "rule";
  c.suite = eval::Suite::kManip;
  c.manip.horizon = 3;
  c.eval = protocol(1, 1, 1);
  c.label = "Ours";
  // A policy scored by the window on the mazes (the CEC policy's default) is plain on Lift.
  ConstantPolicy idle(torch::zeros({1, 7}));
  REQUIRE(idle.scored_by_window());
  const auto row = eval::run_evaluation(c, idle, "constant", dir);
  CHECK_FALSE(row.scored_by_window);
  const std::string summary = core::read_text(dir + "/summary.json");
  CHECK_THAT(summary, Catch::Contains("\"setting\": \"Lift\"") && Catch::Contains("\"paper_rule\": \"plain\""));
  const auto read = eval::read_summary(dir + "/summary.json");
  CHECK(read.method == "Ours");
  CHECK(read.setting == "Lift");
  CHECK(read.rule == "plain");
  CHECK(read.runs == 1);
  // The row a reused evaluation gives (the maze runner's resume) is the row the evaluation returned.
  const auto again = read.result();
  CHECK(again.method == row.method);
  CHECK(again.source == row.source);
  CHECK(again.runs == row.runs);
  CHECK(again.scored_by_window == row.scored_by_window);
  CHECK(again.score.mean == Approx(row.score.mean).margin(1e-6));
  CHECK(again.plain.mean == Approx(row.plain.mean).margin(1e-6));
  CHECK(again.paper_score().std == Approx(row.paper_score().std).margin(1e-6));
  c.setting = "Lift (custom)";
  eval::run_evaluation(c, idle, "constant", dir);
  CHECK(eval::read_summary(dir + "/summary.json").setting == "Lift (custom)");
}
