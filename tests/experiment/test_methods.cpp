// The methods as peers (cec/experiment/methods.h): CEC first, then the registry's methods in its
// order, each with every function; an unknown name is refused naming the file and listing them;
// the policy sources of an evaluation, one per policy kind.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "cec/baselines/method_registry.h"
#include "cec/core/error.h"
#include "cec/experiment/methods.h"
#include "cec/experiment/policy_loading.h"
#include "test_paths.h"

using namespace cec;

TEST_CASE("the trained methods are CEC and the registry's methods, each complete") {
  const auto methods = experiment::trained_methods();
  std::vector<std::string> names;
  for (const auto& m : methods) {
    names.push_back(m.name);
    CHECK(m.train);
    CHECK(m.load);
    CHECK(m.eval_policy);
    CHECK(m.export_run);
    // Only CEC takes the evaluation's memory rule; a registered method keeps its own.
    CHECK(m.takes_memory_rule == (m.name == models::kCecMethod));
  }
  std::vector<std::string> expected{models::kCecMethod};
  for (const auto& e : baselines::registered_methods()) expected.push_back(e.name);
  CHECK(names == expected);
  CHECK(names == std::vector<std::string>{"cec", "dt", "at", "bc_rnn", "bcq", "cql"});  // this binary's
  CHECK(experiment::find_trained_method("bcq", "x.yaml").name == "bcq");
  CHECK_THROWS_WITH(experiment::find_trained_method("toy_linear", "run/config.yaml"),
                    "run/config.yaml: method: expected one of: cec, dt, at, bc_rnn, bcq, cql (the methods this binary "
                    "has), found 'toy_linear'");
}

TEST_CASE("the policy sources: one per policy kind, a PPO run folder resolves to its final policy") {
  const auto& sources = experiment::policy_sources();
  const auto kinds = core::EnumNames<eval::PolicyKind>::values();
  REQUIRE(sources.size() == kinds.size());
  for (size_t i = 0; i < kinds.size(); ++i) {
    CHECK(sources[i].kind == kinds[i].first);
    CHECK(&experiment::policy_source(kinds[i].first) == &sources[i]);
  }
  const std::string dir = std::string(CEC_BINARY_DIR) + "/test_policy_sources";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // A folder without the file is refused naming it; with it, the folder names its final policy.
  CHECK_THROWS_WITH(experiment::policy_source(eval::PolicyKind::kPpo).resolve(dir),
                    Catch::Contains(dir) && Catch::Contains("policy_final.pt"));
  std::ofstream(dir + "/policy_final.pt") << "x";
  CHECK(experiment::resolve_policy_file(eval::PolicyKind::kPpo, dir) == dir + "/policy_final.pt");
  CHECK_THROWS_WITH(experiment::resolve_policy_file(eval::PolicyKind::kTrained, dir),
                    Catch::Contains("checkpoints/") && Catch::Contains("at least one checkpoint"));
  std::filesystem::remove_all(dir);
}
