// A device the build cannot run is refused when the config is read, naming the key, instead of
// LibTorch's dispatcher dump deep in training (cec/core/device.h).
#include <catch2/catch.hpp>

#include "../cli_run.h"
#include "cec/core/device.h"
#include "cec/core/error.h"

TEST_CASE("devices: cpu runs; cuda and malformed names are refused naming the key") {
  CHECK_NOTHROW(cec::core::require_runnable_device("cpu", "cfg.yaml", "train.device"));
  CHECK_THROWS_WITH(cec::core::require_runnable_device("cuda:0", "cfg.yaml", "train.device"),
                    Catch::Contains("cfg.yaml") && Catch::Contains("train.device") && Catch::Contains("cpu") &&
                        Catch::Contains("'cuda:0'"));
  CHECK_THROWS_AS(cec::core::require_runnable_device("gpu!", "cfg.yaml", "device"), cec::InputError);
}

TEST_CASE("cec train and cec collect ppo refuse train.device / device cuda before running", "[cli]") {
  const auto train = cec::test::cec_cli("train scripts/configs/train_synthetic.yaml train.device=cuda:0 train.steps=1");
  INFO(train.output);
  CHECK(train.code != 0);
  CHECK_THAT(train.output, Catch::Contains("train.device") && Catch::Contains("'cuda:0'"));
  CHECK_THAT(train.output, !Catch::Contains("empty_strided") && !Catch::Contains("frame #"));
  const auto ppo = cec::test::cec_cli("collect ppo scripts/configs/ppo_goal_maze_cpu.yaml device=cuda --out /tmp/cec_no_such_run");
  INFO(ppo.output);
  CHECK(ppo.code != 0);
  CHECK_THAT(ppo.output, Catch::Contains("device") && Catch::Contains("'cuda'"));
}

TEST_CASE("cec collect ppo refuses record_obs, an option that once was accepted and did nothing", "[cli]") {
  const auto ppo = cec::test::cec_cli("collect ppo scripts/configs/ppo_goal_maze_cpu.yaml record_obs=false --out /tmp/cec_no_such_run");
  INFO(ppo.output);
  CHECK(ppo.code != 0);
  CHECK_THAT(ppo.output, Catch::Contains("record_obs"));
}
