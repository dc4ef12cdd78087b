// Tests of the cec-run-policy binary (cec/export/runner): maze and manipulation runs, spec errors.
#include <catch2/catch.hpp>
#include <torch/script.h>
#include <torch/torch.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>

#include "cec/eval/cec_eval_policy.h"
#include "cec/eval/evaluator.h"
#include "cec/export/policy_export.h"
#include "envs/manip/manip_task_env.h"
#include "envs/maze/maze_env.h"
#include "export/fixtures.h"
#include "test_paths.h"

using namespace cec::export_test;
using cec::exporting::export_policy;

TEST_CASE("cec-run-policy drives a maze task", "[export][runner]") {
  const fs::path runner = fs::path(CEC_BINARY_DIR) / "cec-run-policy";
  REQUIRE(fs::exists(runner));
  CecPolicyOptions o = small_maze("symbolic");
  CecPolicy policy(o);
  const auto dir = temp_dir("runner");
  const auto path = (dir / "policy.pt").string();
  cec::exporting::save_exported(export_policy(*policy), path);
  const auto out = dir / "out.txt";
  const std::string cmd = runner.string() + " " + path +
                          " --env goal_maze --difficulty 1 --episodes 3 --seed 5 --horizon 40 > " + out.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string text = read_text(out);
  INFO(text);
  REQUIRE(rc == 0);
  CHECK_THAT(text, Catch::Contains("episode 0: success") && Catch::Contains("episode 2: success") &&
                       Catch::Contains("summary: episodes 3"));

  // A manipulation policy (low-dim keys, GMM) on Lift.
  CecPolicy manip(small_manip("batch", 0));
  cec::exporting::save_exported(export_policy(*manip), path);
  const int rc_manip = std::system(
      (runner.string() + " " + path + " --env lift --episodes 2 --horizon 5 > " + out.string() + " 2>&1").c_str());
  const std::string manip_text = read_text(out);
  INFO(manip_text);
  CHECK(rc_manip == 0);
  CHECK_THAT(manip_text, Catch::Contains("episode 1: success 0 return 0.000 steps 5") && Catch::Contains("summary: episodes 2"));

  // A policy whose observations the env cannot produce is refused, naming the key.
  CecPolicyOptions bad = small_maze("symbolic");
  bad.observations({{"depth", {4, 9, 9}, cec::core::DType::kUInt8}});
  CecPolicy bad_policy(bad);
  cec::exporting::save_exported(export_policy(*bad_policy), path);
  const int rc2 = std::system((runner.string() + " " + path + " --env goal_maze --episodes 1 > " + out.string() + " 2>&1").c_str());
  CHECK(rc2 != 0);
  CHECK_THAT(read_text(out), Catch::Contains("obs['depth']"));
  fs::remove_all(dir);
}

namespace {

struct Episode {
  int success = 0;
  int64_t steps = 0;
};

std::vector<Episode> runner_episodes(const std::string& text) {
  std::vector<Episode> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    int e = 0, s = 0;
    double ret = 0;
    long long steps = 0;
    if (std::sscanf(line.c_str(), "episode %d: success %d return %lf steps %lld", &e, &s, &ret, &steps) == 4)
      out.push_back({s, steps});
  }
  return out;
}

std::vector<Episode> evaluator_episodes(CecPolicy policy, const std::function<std::unique_ptr<cec::envs::Env>()>& make,
                                        int episodes, uint64_t seed, double difficulty) {
  cec::eval::CecEvalPolicy p(policy, false, "native", /*greedy=*/true, seed, /*gmm_mode=*/true);
  cec::eval::EvaluatorOptions o;
  o.runs = 1;
  o.batch = 1;
  o.seed = seed;
  o.sequencing.test_episodes = episodes;
  const auto r = cec::eval::evaluate([&](int) { return make(); }, p, o, difficulty);
  std::vector<Episode> out;
  for (const auto& e : r.episodes) out.push_back({e.success ? 1 : 0, e.length});
  return out;
}

}  // namespace

TEST_CASE("cec-run-policy plays the evaluator's episodes of run 0: same successes and lengths", "[export][runner]") {
  const fs::path runner = fs::path(CEC_BINARY_DIR) / "cec-run-policy";
  REQUIRE(fs::exists(runner));
  const auto dir = temp_dir("runner_eval");
  const auto path = (dir / "policy.pt").string();
  const auto out = dir / "out.txt";
  auto run = [&](const std::string& flags) {
    const int rc = std::system((runner.string() + " " + path + " " + flags + " > " + out.string() + " 2>&1").c_str());
    const std::string text = read_text(out);
    INFO(text);
    REQUIRE(rc == 0);
    return runner_episodes(text);
  };
  auto same = [](const std::vector<Episode>& a, const std::vector<Episode>& b) {
    REQUIRE(a.size() == b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      CHECK(a[i].success == b[i].success);
      CHECK(a[i].steps == b[i].steps);
    }
  };
  // A maze: a decisive random policy in a one-room goal maze succeeds in some episodes only, at
  // different lengths, so the comparison sees the episodes' contents.
  torch::manual_seed(4);
  CecPolicy maze(small_maze("symbolic"));
  spread_logits(maze);
  cec::exporting::save_exported(export_policy(*maze), path);
  cec::envs::maze::MazeEnvOptions mo;
  mo.task = "goal_maze";
  mo.observation = cec::envs::maze::ObservationMode::kSymbolic;
  mo.symbolic_size = 9;
  mo.difficulty = 1;
  mo.horizon = 40;
  const auto maze_native = evaluator_episodes(maze, [&] { return cec::envs::maze::make_env(mo); }, 6, 5, 1.0);
  same(run("--env goal_maze --difficulty 1 --episodes 6 --seed 5 --horizon 40"), maze_native);
  int maze_successes = 0;
  for (const auto& e : maze_native) maze_successes += e.success;
  CHECK(maze_successes > 0);  // mixed outcomes: the comparison is not between all-failures
  CHECK(maze_successes < 6);
  // Lift, low-dim, GMM: the exported most-likely-mode action is the evaluator's gmm_mode.
  torch::manual_seed(5);
  CecPolicy manip(small_manip("batch", 0));
  cec::exporting::save_exported(export_policy(*manip), path);
  cec::envs::manip::ManipEnvOptions lo;
  lo.horizon = 8;
  const auto lift_native =
      evaluator_episodes(manip, [&] { return std::make_unique<cec::envs::manip::ManipTaskEnv>(lo); }, 2, 7, 0.0);
  same(run("--env lift --episodes 2 --seed 7 --horizon 8"), lift_native);
  // With a camera (24x24 agentview; the env renders both cameras at the policy's size).
  torch::manual_seed(6);
  CecPolicy camera(small_manip("batch", 1));
  camera->eval();
  cec::exporting::save_exported(export_policy(*camera), path);
  lo.horizon = 4;
  lo.cameras = true;
  lo.image_size = 24;
  const auto camera_native =
      evaluator_episodes(camera, [&] { return std::make_unique<cec::envs::manip::ManipTaskEnv>(lo); }, 2, 9, 0.0);
  same(run("--env lift --episodes 2 --seed 9 --horizon 4"), camera_native);
  fs::remove_all(dir);
}
