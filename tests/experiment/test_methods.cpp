// The methods as peers (cec/experiment/methods.h): CEC first, then the registry's methods in its
// order, each with every function; an unknown name is refused naming the file and listing them.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include "cec/baselines/method_registry.h"
#include "cec/core/error.h"
#include "cec/experiment/methods.h"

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
