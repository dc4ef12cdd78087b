// Loading trained runs for evaluation and export (cec/experiment/policy_loading.h): a run folder
// means its newest checkpoint with the run's config.yaml, a checkpoint file means itself; the
// method in config.yaml decides CEC or baseline; bad paths are input errors naming them.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "cec/core/yaml_bind.h"
#include "cec/core/error.h"
#include "cec/eval/eval_run.h"
#include "cec/experiment/policy_loading.h"
#include "cec/rl/ppo_policy.h"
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
  c.source = train::DataSource::kSynthetic;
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
  // The one run loader: the method from config.yaml, the newest checkpoint, CEC's policy.
  const auto run = experiment::load_run(result.run_dir);
  CHECK(run.files.method == "cec");
  CHECK(run.files.checkpoint == newest);
  REQUIRE(run.cec);
  CHECK_FALSE(run.baseline);
  CHECK(train_test::same_parameters(**run.cec, *from_run));

  std::string resolved;
  auto policy = experiment::load_eval_policy(eval::PolicyKind::kTrained, result.run_dir, false, "", &resolved);
  CHECK(resolved == newest);
  CHECK(policy->name() == newest);  // no label: the checkpoint
  CHECK(policy->scored_by_window());
  CHECK(experiment::load_eval_policy(eval::PolicyKind::kTrained, result.run_dir, false, "Ours")->name() == "Ours");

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
  CHECK(experiment::find_run(result.run_dir).method == "dt");
  // A baseline run follows its method's memory rule: either value of reset_each_episode is refused
  // instead of dropped.
  for (const bool value : {true, false})
    REQUIRE_THROWS_WITH(experiment::load_eval_policy(eval::PolicyKind::kTrained, result.run_dir, value, ""),
                        Catch::Contains("reset_each_episode") && Catch::Contains("baseline") &&
                            Catch::Contains(value ? "found true" : "found false"));
  REQUIRE_THROWS_WITH(experiment::load_cec_policy(result.run_dir),
                      Catch::Contains("a CEC run") && Catch::Contains("a run of dt"));
  REQUIRE_THROWS_WITH(experiment::find_run(root + "/absent"), Catch::Contains("no such file or folder"));
  // A method no binary registered (here: a toy's run read by a binary without it) names the
  // config and lists the methods this binary has.
  std::ofstream(result.run_dir + "/config.yaml") << "method: toy_linear\n";
  REQUIRE_THROWS_WITH(experiment::load_run(result.run_dir),
                      Catch::Contains(result.run_dir + "/config.yaml: method: expected one of: cec, dt, at, bc_rnn, bcq, "
                                                       "cql (the methods this binary has), found 'toy_linear'"));
  REQUIRE_THROWS_WITH(experiment::load_eval_policy(eval::PolicyKind::kPpo, root + "/empty", false, ""),
                      Catch::Contains("policy_final.pt"));
  // An unknown policy kind is refused where the eval config is read.
  eval::EvalConfig read;
  REQUIRE_THROWS_WITH(config::from_yaml(YAML::Load("policy: oracle\n"), read, "", "eval.yaml"),
                      Catch::Contains("eval.yaml") && Catch::Contains("'policy'") &&
                          Catch::Contains("one of: trained, ppo,") && Catch::Contains("oracle"));
}

TEST_CASE("reset_each_episode for a PPO policy: left out or true resets its GRU state at each episode, false carries it") {
  torch::manual_seed(3);
  rl::PolicyArch arch;
  arch.field = "symbolic";
  arch.obs_shape = {4, 5, 5};
  arch.num_actions = 6;
  arch.hidden = 16;
  arch.symbolic.channels({8, 8}).out_dim(16).view(cec::models::PlaneView::kRaw);
  rl::PpoPolicy net(arch, rl::build_actor_critic(arch));
  {
    // Weights drawn plainly (the initialisation's small actor gain gives one action everywhere),
    // so that the carried state moves the argmax.
    torch::NoGradGuard no_grad;
    for (auto& p : net.net()->parameters()) p.normal_(0, 0.5);
  }
  const std::string root = train_test::fresh_dir("policy_loading_ppo_reset");
  const std::string file = root + "/policy.pt";
  net.save(file);

  const int64_t n = 32;
  std::vector<torch::Tensor> obs;
  for (int t = 0; t < 4; ++t) obs.push_back(torch::randint(0, 4, {n, 4, 5, 5}, torch::kUInt8));
  // Episode starts at steps 0 and 3 of every run.
  const auto start = torch::ones({n}, torch::kBool), go_on = torch::zeros({n}, torch::kBool);
  const std::vector<torch::Tensor> first{start, go_on, go_on, start};

  // The expected actions at step 3, computed with PpoPolicy::act directly.
  auto expected = [&](bool reset) {
    torch::Tensor h = net.initial_state(n), a;
    for (int t = 0; t < 4; ++t) {
      const auto out = net.act(obs[t], h, reset ? first[t] : (t == 0 ? start : go_on), true);
      h = out.h_nh;
      a = out.actions_n;
    }
    return a;
  };
  const auto with_reset = expected(true), carried = expected(false);
  // The GRU state matters here (else the test could not tell the two apart).
  REQUIRE_FALSE(torch::equal(with_reset, carried));

  auto play = [&](std::optional<bool> reset) {
    auto policy = experiment::load_eval_policy(eval::PolicyKind::kPpo, file, reset, "oracle");
    policy->begin(n, 0);
    torch::Tensor a;
    for (int t = 0; t < 4; ++t) a = policy->act({{"symbolic", obs[t]}}, first[t]);
    return a;
  };
  CHECK(torch::equal(play(std::nullopt), with_reset));  // the policy's own rule, as trained
  CHECK(torch::equal(play(true), with_reset));
  CHECK(torch::equal(play(false), carried));
}
