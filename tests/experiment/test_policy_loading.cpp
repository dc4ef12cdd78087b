// Loading trained runs for evaluation and export (cec/experiment/policy_loading.h): a run folder
// means its newest checkpoint with the run's config.yaml, a checkpoint file means itself; the
// method in config.yaml decides CEC or baseline; bad paths are input errors naming them.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "cec/config/yaml_bind.h"
#include "cec/core/error.h"
#include "cec/experiment/policy_loading.h"
#include "cec/train/checkpoint.h"
#include "cec/train/train_run.h"
#include "train/train_fixtures.h"

using namespace cec;
namespace fs = std::filesystem;

namespace {
// A CEC run of 4 steps on synthetic data with checkpoints at steps 2 and 4.
train::TrainConfig tiny_run(const std::string& runs_dir) {
  train::TrainConfig c;
  c.name = "tiny";
  c.runs_dir = runs_dir;
  c.source = "synthetic";
  c.synthetic = train_test::tiny_source();
  c.policy = train_test::tiny_policy();
  c.synthetic.obs_dim = 4;
  c.train.steps = 4;
  c.train.total_steps = 4;
  c.train.warmup_steps = 1;
  c.train.checkpoint_every = 2;
  c.train.log_every = 1;
  c.tensorboard = false;
  return c;
}
}  // namespace

TEST_CASE("a CEC run folder loads its newest checkpoint, the checkpoint file loads itself") {
  const std::string root = train_test::fresh_dir("policy_loading_cec");
  const auto config = tiny_run(root);
  train::validate(config, "test");
  const auto result = train::run_training(config, false, config::dump(config::to_yaml(config)), "test");
  const auto checkpoints = train::list_checkpoints(result.run_dir + "/checkpoints");
  REQUIRE(checkpoints.size() == 2);
  const std::string newest = checkpoints.back().second, older = checkpoints.front().second;

  std::string used;
  auto from_run = experiment::load_cec_policy(result.run_dir, &used);
  CHECK(used == newest);
  auto from_file = experiment::load_cec_policy(newest);
  CHECK(train_test::same_parameters(*from_run, *from_file));
  auto from_older = experiment::load_cec_policy(older, &used);
  CHECK(used == older);
  CHECK_FALSE(train_test::same_parameters(*from_run, *from_older));  // four steps vs two
  CHECK_FALSE(experiment::is_baseline_run(result.run_dir));

  std::string resolved;
  auto policy = experiment::load_eval_policy("cec", result.run_dir, false, "", &resolved);
  CHECK(resolved == newest);
  CHECK(policy->name() == newest);  // no label: the checkpoint
  CHECK(policy->scored_by_window());
  CHECK(experiment::load_eval_policy("cec", result.run_dir, false, "Ours")->name() == "Ours");

  // The same folder read as a baseline's run is refused by config.yaml's method.
  REQUIRE_THROWS_WITH(experiment::load_baseline_algorithm(result.run_dir),
                      Catch::Contains(result.run_dir + "/config.yaml"));
}

TEST_CASE("bad runs: missing paths, no checkpoints, no config, another method, an unknown kind") {
  const std::string root = train_test::fresh_dir("policy_loading_bad");
  REQUIRE_THROWS_WITH(experiment::load_cec_policy(root + "/absent"),
                      Catch::Contains(root + "/absent") && Catch::Contains("no such file or folder"));
  fs::create_directories(root + "/empty/checkpoints");
  REQUIRE_THROWS_WITH(experiment::load_cec_policy(root + "/empty"),
                      Catch::Contains("checkpoints/") && Catch::Contains("at least one checkpoint"));
  // A checkpoint without the run's config.yaml beside checkpoints/.
  const auto config = tiny_run(root);
  const auto result = train::run_training(config, false, config::dump(config::to_yaml(config)), "test");
  fs::remove(result.run_dir + "/config.yaml");
  REQUIRE_THROWS_WITH(experiment::load_cec_policy(result.run_dir), Catch::Contains("config.yaml"));
  // config.yaml of a baseline method: a baseline run, not a CEC one.
  std::ofstream(result.run_dir + "/config.yaml") << "method: dt\n";
  CHECK(experiment::is_baseline_run(result.run_dir));
  // reset_each_episode is CEC's: a baseline run refuses it instead of dropping it.
  REQUIRE_THROWS_WITH(experiment::load_eval_policy("cec", result.run_dir, true, ""),
                      Catch::Contains("reset_each_episode") && Catch::Contains("baseline"));
  REQUIRE_THROWS_WITH(experiment::load_cec_policy(result.run_dir),
                      Catch::Contains("a CEC run") && Catch::Contains("a run of dt"));
  CHECK_FALSE(experiment::is_baseline_run(root + "/absent"));
  REQUIRE_THROWS_WITH(experiment::load_eval_policy("ppo", root + "/empty", false, ""),
                      Catch::Contains("policy_final.pt"));
  REQUIRE_THROWS_WITH(experiment::load_eval_policy("oracle", root + "/empty", false, ""),
                      Catch::Contains("one of: cec, ppo") && Catch::Contains("'oracle'"));
}
