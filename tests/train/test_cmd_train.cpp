// `cec train` as a user runs it: the synthetic smoke config into a run folder, the resolved
// config, metrics and checkpoints it leaves, --resume, and config errors naming the key.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cec/core/fs.h"
#include "cec/train/checkpoint.h"
#include "cli_run.h"
#include "train_fixtures.h"

namespace {
using cec::test::cec_cli;
using cec::test::Run;

size_t lines(const std::string& path) {
  const std::string t = cec::core::read_text(path);
  return static_cast<size_t>(std::count(t.begin(), t.end(), '\n'));
}
}  // namespace

TEST_CASE("cec train runs the synthetic config into its run folder and resumes it", "[cli]") {
  const std::string runs = train_test::fresh_dir("cli_runs");
  const std::string base = "train scripts/configs/train_synthetic.yaml runs_dir=" + runs +
                           " name=smoke train.log_every=2 train.checkpoint_every=4";
  const Run first = cec_cli(base + " train.steps=6");
  INFO(first.output);
  REQUIRE(first.code == 0);
  const std::string dir = runs + "/smoke";
  const std::string config = cec::core::read_text(dir + "/config.yaml");
  REQUIRE(config.find("cross_episodic: true") != std::string::npos);  // resolved defaults are written
  REQUIRE(config.find("steps: 6") != std::string::npos);
  REQUIRE(lines(dir + "/metrics.csv") == 1 + 3);
  auto ckpts = cec::train::list_checkpoints(dir + "/checkpoints");
  REQUIRE(ckpts.size() == 2);
  REQUIRE(ckpts.back().first == 6);

  // The same name again without --resume would overwrite the run: refused.
  const Run again = cec_cli(base + " train.steps=6");
  REQUIRE(again.code == 2);
  REQUIRE_THAT(again.output, Catch::Contains("--resume") && Catch::Contains("smoke"));

  const Run resumed = cec_cli(base + " train.steps=10 --resume");
  INFO(resumed.output);
  REQUIRE(resumed.code == 0);
  REQUIRE_THAT(resumed.output, Catch::Contains("steps 6 -> 10"));
  REQUIRE(lines(dir + "/metrics.csv") == 1 + 5);
  REQUIRE(cec::train::list_checkpoints(dir + "/checkpoints").back().first == 10);
}

TEST_CASE("cec train config errors name the key", "[cli]") {
  const Run unknown = cec_cli("train scripts/configs/train_synthetic.yaml train.warmup=3");
  REQUIRE(unknown.code == 2);
  REQUIRE_THAT(unknown.output, Catch::Contains("train.warmup") && Catch::Contains("warmup_steps"));
  const Run wrong_type = cec_cli("train scripts/configs/train_synthetic.yaml train.lr=fast");
  REQUIRE(wrong_type.code == 2);
  REQUIRE_THAT(wrong_type.output, Catch::Contains("train.lr") && Catch::Contains("'fast'"));
  const Run mismatch = cec_cli("train scripts/configs/train_synthetic.yaml synthetic.chunk_len=64");
  REQUIRE(mismatch.code == 2);
  REQUIRE_THAT(mismatch.output, Catch::Contains("synthetic.chunk_len") && Catch::Contains("context_len"));
  const Run preset = cec_cli("train scripts/configs/train_synthetic.yaml preset=atari");
  REQUIRE(preset.code == 2);
  REQUIRE_THAT(preset.output, Catch::Contains("preset") && Catch::Contains("maze, manip"));
}

TEST_CASE("a file-size limit (disk full) stops cec train with an error naming the file, no partial file") {
  // `ulimit -f 200`: files up to 200 KiB; the synthetic policy's checkpoint is ~480 KB. Before,
  // LibTorch's archive writer threw from a destructor and the process aborted (terminate) with a
  // half-written step_*.pt.tmp; SIGXFSZ killed it outright under a file-size limit.
  const std::string dir = std::string(CEC_BINARY_DIR) + "/test_cmd_train_full";
  std::filesystem::remove_all(dir);
  const auto r = cec::test::shell("ulimit -f 200; CEC_THREADS=1 " + std::string(CEC_BINARY_DIR) +
                                  "/cec train scripts/configs/train_synthetic.yaml runs_dir=" + dir +
                                  " name=full train.steps=20 train.checkpoint_every=10");
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Catch::Contains("cec train: error: " + dir + "/full/checkpoints/step_00000010.pt.tmp: write of") &&
                           Catch::Contains("File too large"));
  CHECK_THAT(r.output, !Catch::Contains("terminate called"));
  CHECK_FALSE(std::filesystem::exists(dir + "/full/checkpoints/step_00000010.pt.tmp"));
  CHECK_FALSE(std::filesystem::exists(dir + "/full/checkpoints/step_00000010.pt"));
  // What was written before (the config, the metrics rows) is intact.
  CHECK_THAT(cec::core::read_text(dir + "/full/config.yaml"), Catch::Contains("name: full"));
}
