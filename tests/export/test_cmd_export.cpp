// Test of `cec export` (cec/cli/cmd_export.cpp) on a freshly trained synthetic run.
#include <catch2/catch.hpp>
#include <torch/script.h>
#include <torch/torch.h>

#include <cstdlib>
#include <string>

#include "cec/export/policy_export.h"
#include "export/fixtures.h"
#include "test_paths.h"
#include "skip.h"

using namespace cec::export_test;
using cec::exporting::export_policy;

TEST_CASE("`cec export` writes a trained run's policy", "[export][cli]") {
  const fs::path cec_bin = fs::path(CEC_BINARY_DIR) / "cec";
  if (!fs::exists(cec_bin)) {
    CEC_SKIP("setup", cec_bin << " is not built");
  }
  const auto dir = temp_dir("cli");
  const std::string config = std::string(CEC_SOURCE_DIR) + "/scripts/configs/train_synthetic.yaml";
  const std::string log = (dir / "log.txt").string();
  REQUIRE(std::system(("CEC_THREADS=1 " + cec_bin.string() + " train " + config + " runs_dir=" + dir.string() +
                       " train.total_steps=30 train.warmup_steps=5 train.checkpoint_every=30 > " + log + " 2>&1")
                          .c_str()) == 0);
  const std::string out = (dir / "policy.pt").string();
  const int rc = std::system((cec_bin.string() + " export " + (dir / "synthetic").string() + " --out " + out + " > " + log +
                              " 2>&1").c_str());
  const std::string text = read_text(log);
  INFO(text);
  REQUIRE(rc == 0);
  CHECK_THAT(text, Catch::Contains("\"exported\"") && Catch::Contains("step_00000030.pt") && Catch::Contains("check_max_abs_diff"));
  std::string meta;
  auto m = cec::exporting::load_exported(out, &meta);
  CHECK_THAT(meta, Catch::Contains("\"key\": \"state\"") && Catch::Contains("step_00000030.pt") &&
                       Catch::Contains("\"n_actions\": 4"));
  CHECK(m.attr("memory_slots").toInt() == 16);
  CHECK(std::system((cec_bin.string() + " export " + (dir / "missing").string() + " --out " + out + " > " + log + " 2>&1")
                        .c_str()) != 0);
  CHECK_THAT(read_text(log), Catch::Contains("missing: expected a training run folder or checkpoint file"));
  fs::remove_all(dir);
}
