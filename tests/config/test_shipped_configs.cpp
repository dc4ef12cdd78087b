// The Lift/Can and baseline configs as shipped: each train config loads as `cec train` reads it
// and passes the cross-section checks, its loader reads exactly the policy's keys, and every key the policy reads
// is a field of the env its eval config builds, with the same shape and dtype.
#include <catch2/catch.hpp>

#include <filesystem>

#include "cec/baselines/rc/at.h"
#include "cec/baselines/rc/dt.h"
#include "cec/baselines/robomimic/bc_rnn.h"
#include "cec/baselines/robomimic/bcq.h"
#include "cec/baselines/robomimic/cql.h"
#include "cec/config/train_config_file.h"
#include "cec/core/yaml_bind.h"
#include "cec/eval/eval_run.h"
#include "test_paths.h"

using namespace cec;

namespace {
// The configs name their curriculum files relative to the source folder, as users run them.
struct InSourceDir {
  std::filesystem::path old = std::filesystem::current_path();
  InSourceDir() { std::filesystem::current_path(CEC_SOURCE_DIR); }
  ~InSourceDir() { std::filesystem::current_path(old); }
};
}  // namespace

TEST_CASE("Lift/Can train and eval configs agree with each other and with the env", "[manip]") {
  InSourceDir here;
  for (const std::string task : {"lift", "can"}) {
    for (const std::string variant : {"", "_image"}) {
      const std::string file = "scripts/configs/train_" + task + "_mh" + variant + ".yaml";
      INFO(file);
      const train::TrainConfig tc = config::load_train_config(file, {});
      REQUIRE_NOTHROW(train::validate(tc, file));
      CHECK(tc.name == task + "_mh" + variant);
      CHECK(tc.data.curriculum.levels.size() == 3);  // worse -> okay -> better
      CHECK(tc.data.curriculum.sources == std::vector<std::string>{task + "/mh/" +
                                                                   (variant.empty() ? "low_dim" : "image") + ".hdf5"});
      std::vector<std::string> policy_keys;
      for (const auto& k : tc.policy.observations()) policy_keys.push_back(k.key);
      std::vector<std::string> loader_keys = tc.data.loader.obs_keys;
      std::sort(policy_keys.begin(), policy_keys.end());
      std::sort(loader_keys.begin(), loader_keys.end());
      CHECK(policy_keys == loader_keys);

      const std::string eval_file = "scripts/configs/eval_" + task + ".yaml";
      auto ec = config::load_options<eval::EvalConfig>(eval_file, {});
      REQUIRE_NOTHROW(eval::validate(ec, eval_file));
      CHECK(ec.manip.task == task);
      ec.manip.cameras = !variant.empty();
      const auto env = eval::make_eval_env(ec, eval_file);
      for (const auto& k : tc.policy.observations()) {
        const int f = env->spec().field(k.key);
        INFO(k.key);
        REQUIRE(f >= 0);
        CHECK(env->spec().observations[f].shape == k.shape);
        CHECK(env->spec().observations[f].dtype == k.dtype);
      }
      CHECK(env->spec().action.dim == tc.policy.action_spec().action_dim);
    }
  }
  // robomimic's protocol: Lift 5 runs x 10 episodes, Can 10 x 5.
  const auto lift = config::load_options<eval::EvalConfig>("scripts/configs/eval_lift.yaml", {});
  const auto can = config::load_options<eval::EvalConfig>("scripts/configs/eval_can.yaml", {});
  CHECK(lift.eval.runs == 5);
  CHECK(lift.eval.sequencing.test_episodes == 10);
  CHECK(can.eval.runs == 10);
  CHECK(can.eval.sequencing.test_episodes == 5);
}

TEST_CASE("baseline train configs load, validate, and read what their eval env gives", "[baselines]") {
  InSourceDir here;
  struct Case {
    std::string train, eval;
    bool cameras = false;
  };
  std::vector<Case> cases;
  for (const std::string m : {"dt", "at"})
    for (const std::string d : {"md", "sd"})
      cases.push_back({"train_" + m + "_goal_maze_" + d + ".yaml", "eval_goal_maze_cpu.yaml"});
  for (const std::string m : {"bc_rnn", "bcq", "cql"})
    for (const std::string task : {"lift", "can"}) {
      cases.push_back({"train_" + m + "_" + task + ".yaml", "eval_" + task + ".yaml"});
      cases.push_back({"train_" + m + "_" + task + "_image.yaml", "eval_" + task + ".yaml", true});
    }
  for (const auto& c : cases) {
    const std::string file = "scripts/configs/" + c.train;
    INFO(file);
    const auto config = config::load_baseline_config(file, {});
    REQUIRE_NOTHROW(baselines::validate(config, file));
    CHECK(file.find("train_" + config.method + "_") != std::string::npos);
    CHECK(config.name + ".yaml" == c.train.substr(6));
    auto ec = config::load_options<eval::EvalConfig>("scripts/configs/" + c.eval, {});
    ec.manip.cameras = c.cameras;
    const auto env = eval::make_eval_env(ec, c.eval);
    for (const auto& k : baselines::observation_spec(config)) {
      INFO(k.key);
      const int f = env->spec().field(k.key);
      REQUIRE(f >= 0);
      CHECK(env->spec().observations[f].shape == k.shape);
      CHECK(env->spec().observations[f].dtype == k.dtype);
    }
    if (config.method == "dt") CHECK(env->spec().action.num_actions == config.options<baselines::rc::DtOptions>().model.n_actions);
    if (config.method == "at") CHECK(env->spec().action.num_actions == config.options<baselines::rc::AtOptions>().model.n_actions);
    if (config.method == "bc_rnn") CHECK(env->spec().action.dim == config.options<baselines::robomimic::BcRnnOptions>().action_dim);
    if (config.method == "bcq") CHECK(env->spec().action.dim == config.options<baselines::robomimic::BcqOptions>().action_dim);
    if (config.method == "cql") CHECK(env->spec().action.dim == config.options<baselines::robomimic::CqlOptions>().action_dim);
    // The models fit the data the config names: the curriculum's sources are the quickstart's
    // stores or the MH files, which tests do not ship; the networks must still build.
    REQUIRE_NOTHROW(baselines::make_algorithm(config));
  }
}
