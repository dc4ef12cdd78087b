// Tests of the cec-run-policy binary (cec/export/runner): maze and manipulation runs, spec errors.
#include <catch2/catch.hpp>
#include <torch/script.h>
#include <torch/torch.h>

#include <cstdlib>
#include <string>

#include "cec/export/policy_export.h"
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
  bad.observations({{"depth", {4, 9, 9}, "uint8"}});
  CecPolicy bad_policy(bad);
  cec::exporting::save_exported(export_policy(*bad_policy), path);
  const int rc2 = std::system((runner.string() + " " + path + " --env goal_maze --episodes 1 > " + out.string() + " 2>&1").c_str());
  CHECK(rc2 != 0);
  CHECK_THAT(read_text(out), Catch::Contains("obs['depth']"));
  fs::remove_all(dir);
}
