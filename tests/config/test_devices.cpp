// A device the build cannot run is refused when the config is read, naming the key, instead of
// LibTorch's dispatcher dump deep in training (cec/core/device.h).
#include <catch2/catch.hpp>

#include "../cli_run.h"
#include <filesystem>
#include <fstream>

#include "cec/config/train_config_file.h"
#include "cec/core/device.h"
#include "cec/core/error.h"

TEST_CASE("devices: cpu runs, cuda and malformed names are refused naming the key") {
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

TEST_CASE("a baseline refuses data.loader keys it does not read, its run folder keeps only the ones it does",
          "[cli]") {
  // On the command line: bc_rnn reads whole episodes (its seq_len), so batch_size would do nothing.
  const auto cli = cec::test::cec_cli("train scripts/configs/train_bc_rnn_lift.yaml data.loader.batch_size=4");
  INFO(cli.output);
  CHECK(cli.code != 0);
  CHECK_THAT(cli.output, Catch::Contains("train_bc_rnn_lift.yaml") && Catch::Contains("data.loader.batch_size") &&
                             Catch::Contains("only data.loader.obs_keys and data.loader.hwc_keys"));
  // In the file; obs_keys alone and the data_file preset's loader section (CEC's sequence layout)
  // are accepted.
  const std::string dir = std::string(CEC_BINARY_DIR) + "/test_devices_baseline";
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/bc.yaml";
  std::ofstream(file) << "name: bc\nmethod: bc_rnn\ndata:\n  loader: {obs_keys: [object], c_max: 3}\n";
  CHECK_THROWS_WITH(cec::config::load_baseline_config(file, {}), Catch::Contains("data.loader.c_max"));
  const auto ok = cec::config::load_baseline_config(
      std::string(CEC_SOURCE_DIR) + "/scripts/configs/train_bc_rnn_lift.yaml", {});
  CHECK(ok.data.loader.obs_keys.size() == 4);
  const std::string kept = cec::config::run_config_yaml(ok);
  CHECK_THAT(kept, Catch::Contains("obs_keys") && !Catch::Contains("c_max") && !Catch::Contains("chunk_len"));
  std::ofstream(dir + "/config.yaml") << kept;
  CHECK(cec::config::load_baseline_config(dir + "/config.yaml", {}).data.loader.obs_keys == ok.data.loader.obs_keys);
}
