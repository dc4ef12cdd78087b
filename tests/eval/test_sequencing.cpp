// Fixed and auto sequencing: promotion rules, the cap, and only test-level episodes counted.
#include <catch2/catch.hpp>

#include "cec/core/yaml_bind.h"
#include "cec/core/error.h"
#include "cec/eval/sequencing.h"

using namespace cec::eval;

namespace {
SequencingOptions opts(const std::string& mode) {
  SequencingOptions o;
  o.mode = *cec::core::enum_from_name<SequencingMode>(mode);
  o.levels = {5, 10, 15};
  o.test_episodes = 4;
  o.fixed_episodes = 2;
  o.auto_successes = 3;
  o.auto_cap = 6;
  return o;
}
}  // namespace

TEST_CASE("auto sequencing promotes exactly after k consecutive successes") {
  Sequencer s(opts("auto"), 20);
  REQUIRE(s.difficulty() == 5);
  // A failure resets the streak: S S F S S stays, the third S in a row promotes.
  for (bool ok : {true, true, false, true, true}) {
    s.record(ok);
    REQUIRE(s.difficulty() == 5);
  }
  s.record(true);
  REQUIRE(s.difficulty() == 10);
  s.record(true);
  s.record(true);
  REQUIRE(s.difficulty() == 10);
  s.record(true);
  REQUIRE(s.difficulty() == 15);
}

TEST_CASE("auto sequencing leaves a level after the cap") {
  Sequencer s(opts("auto"), 20);
  for (int i = 0; i < 5; ++i) {
    s.record(false);
    REQUIRE(s.level() == 0);
  }
  s.record(false);
  REQUIRE(s.level() == 1);
}

TEST_CASE("fixed sequencing plays a fixed count per lower level, then scores test episodes") {
  Sequencer s(opts("fixed"), 20);
  std::vector<double> seen;
  while (!s.finished()) {
    seen.push_back(s.difficulty());
    s.record(false);
  }
  REQUIRE(seen == std::vector<double>{5, 5, 10, 10, 15, 15, 20, 20, 20, 20});
  // A second sequencer built after the first finished starts from the bottom (no state shared
  // between instances; that the evaluator gives each run its own is checked in test_evaluator.cpp).
  Sequencer t(opts("fixed"), 20);
  REQUIRE(t.difficulty() == 5);
}

TEST_CASE("mode none plays only the test level") {
  Sequencer s(opts("none"), 20);
  REQUIRE(s.at_test_level());
  REQUIRE(s.difficulty() == 20);
}

TEST_CASE("bad sequencing options are named") {
  // An unknown mode is refused where the config is read, with the accepted names.
  SequencingOptions read;
  REQUIRE_THROWS_WITH(cec::config::from_yaml(YAML::Load("mode: sometimes\n"), read, "eval.sequencing", "eval.yaml"),
                      Catch::Contains("eval.yaml") && Catch::Contains("eval.sequencing.mode") &&
                          Catch::Contains("one of: none, fixed, auto") && Catch::Contains("sometimes"));
  cec::config::from_yaml(YAML::Load("mode: auto\n"), read, "eval.sequencing", "eval.yaml");
  REQUIRE(read.mode == SequencingMode::kAuto);
  auto o = opts("fixed");
  o.fixed_episodes = 0;
  REQUIRE_THROWS_WITH(o.validate("eval.yaml"), Catch::Contains("sequencing.fixed_episodes") && Catch::Contains("0"));
}
