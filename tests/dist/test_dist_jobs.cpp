// Data-parallel jobs of the built `cec` binary, as a user runs them: `cec launch --nproc 2` of a
// training gives the parameters of one process with the whole batch (within 1e-5), resumes
// bitwise, refuses a batch it cannot split; a killed rank stops the other with an error within
// the timeout; the launcher passes the variables and the first failure; a sharded evaluation
// writes the episodes and prints the table of a single-process one.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "cec/config/train_config_file.h"
#include "cec/core/fs.h"
#include "cec/train/checkpoint.h"
#include "cli_run.h"
#include "eval/hand_run.h"
#include "models/cec_policy.h"
#include "models/seeded_init.h"

using namespace cec;
namespace fs = std::filesystem;

namespace {

const std::string kConfig = "scripts/configs/train_synthetic.yaml";

// The folder of the running test case: ctest runs the cases of this file as parallel processes,
// so each has its own, emptied when the case starts.
std::string g_root;
std::string root() {
  REQUIRE(!g_root.empty());
  return g_root;
}
void fresh_root(const std::string& name) {
  g_root = std::string(CEC_BINARY_DIR) + "/test_dist_jobs/" + name;
  fs::remove_all(g_root);
  fs::create_directories(g_root);
}

// The final parameters of run `name` under root().
std::vector<torch::Tensor> final_parameters(const std::string& name) {
  const std::string dir = root() + "/" + name;
  const auto config = config::load_train_config(dir + "/config.yaml", {});
  models::CecPolicy policy(config.policy);
  const auto latest = train::latest_checkpoint(dir + "/checkpoints");
  REQUIRE(latest.has_value());
  train::load_model_weights(*latest, *policy);
  std::vector<torch::Tensor> out;
  for (const auto& p : policy->parameters()) out.push_back(p.detach().clone());
  return out;
}

double max_abs_diff(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
  REQUIRE(a.size() == b.size());
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).abs().max().item<double>());
  return m;
}

std::string train_args(const std::string& name, int steps) {
  return "train " + kConfig + " name=" + name + " runs_dir=" + root() + " train.steps=" + std::to_string(steps) +
         " train.checkpoint_every=3 train.log_every=1 train.dist.check_every=2";
}

}  // namespace

TEST_CASE("cec launch: 2 ranks x batch 2 train like 1 rank x batch 4, resume bitwise, refuse batch 3", "[cli]") {
  fresh_root("train");
  const auto one = test::cec_cli(train_args("one", 6));
  INFO(one.output);
  REQUIRE(one.code == 0);
  const auto two = test::cec_cli("launch --nproc 2 -- cec " + train_args("two", 6));
  INFO(two.output);
  REQUIRE(two.code == 0);
  CHECK_THAT(two.output, Catch::Contains("data-parallel training: 2 ranks, 2 sequences per rank and step"));
  // One line of the result: rank 1 prints nothing.
  CHECK(two.output.find("trained ") == two.output.rfind("trained "));

  const auto p1 = final_parameters("one"), p2 = final_parameters("two");
  const double diff = max_abs_diff(p1, p2);
  INFO("max |one - two| = " << diff);
  CHECK(diff < 1e-5);
  // Training moved the parameters (the comparison is not of two untouched initialisations).
  const auto config = config::load_train_config(root() + "/one/config.yaml", {});
  models::CecPolicy init =
      models::seeded_init(static_cast<uint64_t>(config.train.seed), [&] { return models::CecPolicy(config.policy); });
  std::vector<torch::Tensor> start;
  for (const auto& p : init->parameters()) start.push_back(p.detach());
  CHECK(max_abs_diff(p1, start) > 1e-3);

  // The job's loss is the mean over both ranks' steps: the metrics agree with the single process.
  const std::string m1 = core::read_text(root() + "/one/metrics.csv");
  const std::string m2 = core::read_text(root() + "/two/metrics.csv");
  CHECK(std::count(m2.begin(), m2.end(), '\n') == 7);  // header + 6 rows: rank 0 alone writes
  auto last_loss = [](const std::string& csv) {
    const size_t start = csv.rfind('\n', csv.size() - 2) + 1;
    const size_t a = csv.find(',', start);
    return std::stod(csv.substr(a + 1, csv.find(',', a + 1) - a - 1));
  };
  CHECK(last_loss(m2) == Approx(last_loss(m1)).epsilon(1e-5));

  // 3 steps, then --resume to 6: bitwise the uninterrupted 2-rank run.
  REQUIRE(test::cec_cli("launch --nproc 2 -- cec " + train_args("three", 3)).code == 0);
  const auto resumed = test::cec_cli("launch --nproc 2 -- cec " + train_args("three", 6) + " --resume");
  INFO(resumed.output);
  REQUIRE(resumed.code == 0);
  CHECK_THAT(resumed.output, Catch::Contains("resuming") && Catch::Contains("from step 3"));
  CHECK(max_abs_diff(final_parameters("three"), p2) == 0.0);

  const auto odd = test::cec_cli("launch --nproc 2 -- cec " + train_args("odd", 2) + " synthetic.batch_size=3");
  CHECK(odd.code == 2);
  CHECK_THAT(odd.output, Catch::Contains("synthetic.batch_size") && Catch::Contains("multiple of WORLD_SIZE = 2"));
}

// Rank 1 of a long 2-rank training gets `signal` once rank 0 has logged two steps; returns rank
// 0's exit code, the seconds it took to exit after the signal, and its log.
struct Stopped {
  int code = -1;
  double seconds = 0;
  std::string output;
};
Stopped signal_rank_one(const std::string& name, const std::string& signal, int timeout_s) {
  const std::string run = root() + "/" + name;
  const auto r = test::shell(
      "export CEC_THREADS=1 WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 MASTER_PORT=$(( 20000 + $$ % 20000 )) "
      "CEC_DIST_TIMEOUT_S=" + std::to_string(timeout_s) + "; "
      "B=" + std::string(CEC_BINARY_DIR) + "/cec; ARGS='" + train_args(name, 100000) + "'; "
      "RANK=0 $B $ARGS > " + run + ".rank0.log 2>&1 & P0=$!; "
      "RANK=1 $B $ARGS > " + run + ".rank1.log 2>&1 & P1=$!; "
      "for i in $(seq 1 300); do [ $(cat " + run + "/metrics.csv 2>/dev/null | wc -l) -ge 3 ] && break; sleep 0.1; done; "
      "kill -" + signal + " $P1; T0=$(date +%s.%N); wait $P0; CODE=$?; T1=$(date +%s.%N); kill -9 $P1; "
      "echo \"code=$CODE seconds=$(echo \"$T1 - $T0\" | bc)\"; cat " + run + ".rank0.log");
  Stopped s;
  s.output = r.output;
  const size_t at = r.output.find("code=");
  REQUIRE(at != std::string::npos);
  s.code = std::stoi(r.output.substr(at + 5));
  s.seconds = std::stod(r.output.substr(r.output.find("seconds=") + 8));
  return s;
}

TEST_CASE("a killed rank makes the other stop with an error naming it, well within the timeout") {
  fresh_root("killed");
  const Stopped s = signal_rank_one("killed", "KILL", 60);
  INFO(s.output);
  CHECK(s.code != 0);
  CHECK(s.seconds < 30);  // a reset connection is seen at once
  CHECK_THAT(s.output, Catch::Contains("cec train: error: rank 0 of 2:") && Catch::Contains("failed"));
  CHECK_THAT(s.output, !Catch::Contains("frame #"));  // the message without LibTorch's backtrace
}

TEST_CASE("a hung rank (SIGSTOP) makes the other stop with an error after CEC_DIST_TIMEOUT_S") {
  fresh_root("hung");
  const Stopped s = signal_rank_one("hung", "STOP", 3);
  INFO(s.output);
  CHECK(s.code != 0);
  CHECK(s.seconds >= 2.5);
  CHECK(s.seconds < 30);
  CHECK_THAT(s.output, Catch::Contains("rank 0 of 2") && Catch::Contains("CEC_DIST_TIMEOUT_S = 3 s"));
}

TEST_CASE("cec launch sets the job's variables and returns the first failure, stopping the others", "[cli]") {
  const auto vars = test::cec_cli("launch --nproc 2 -- sh -c 'echo \"rank=$RANK world=$WORLD_SIZE local=$LOCAL_RANK "
                                  "addr=$MASTER_ADDR port=${MASTER_PORT:+set}\"'");
  INFO(vars.output);
  CHECK(vars.code == 0);
  CHECK_THAT(vars.output, Catch::Contains("rank=0 world=2 local=0 addr=127.0.0.1 port=set"));
  CHECK_THAT(vars.output, Catch::Contains("rank=1 world=2 local=1 addr=127.0.0.1 port=set"));

  const auto t0 = std::chrono::steady_clock::now();
  const auto failing =
      test::cec_cli("launch --nproc 3 -- sh -c 'if [ \"$RANK\" = 1 ]; then exit 3; fi; exec sleep 60'");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(failing.output);
  CHECK(failing.code == 3);
  CHECK(seconds < 30);
  CHECK_THAT(failing.output, Catch::Contains("rank 1 exited with status 3"));

  const auto missing = test::cec_cli("launch -- true");
  CHECK(missing.code == 2);
  CHECK_THAT(missing.output, Catch::Contains("--nproc"));
}

TEST_CASE("cec eval sharded over 2 ranks writes the episodes and prints the table of 1 rank", "[cli]") {
  fresh_root("eval");
  const std::string dir = root() + "/evalrun";
  test::write_hand_checkpoint(dir, 1, 5);
  std::ofstream(root() + "/eval.yaml") << "runs_dir: " << root() << "\npolicy: trained\nlabel: hand\n"
                                          "env: {task: goal_maze, observation: symbolic, symbolic_size: 9, "
                                          "difficulty: 1, horizon: 30}\n"
                                          "eval: {runs: 5, threads: 1, seed: 3, "
                                          "sequencing: {mode: none, test_episodes: 6}}\n";
  for (int batch : {3, 5}) {
    INFO("eval.batch " << batch);
    const std::string args = "eval " + root() + "/eval.yaml --checkpoint " + dir + " eval.batch=" + std::to_string(batch);
    const auto single = test::cec_cli(args + " name=single" + std::to_string(batch));
    const auto sharded = test::cec_cli("launch --nproc 2 -- cec " + args + " name=sharded" + std::to_string(batch));
    INFO(single.output << "\n---\n" << sharded.output);
    REQUIRE(single.code == 0);
    REQUIRE(sharded.code == 0);
    auto table = [](const std::string& out) { return out.substr(out.find("| Method")); };
    REQUIRE(single.output.find("| Method") != std::string::npos);
    REQUIRE(sharded.output.find("| Method") != std::string::npos);
    CHECK(table(sharded.output) == table(single.output));
    CHECK(core::read_text(root() + "/sharded" + std::to_string(batch) + "/episodes.csv") ==
          core::read_text(root() + "/single" + std::to_string(batch) + "/episodes.csv"));
    CHECK_THAT(core::read_text(root() + "/sharded" + std::to_string(batch) + "/summary.json"),
               Catch::Contains("\"ranks\": 2"));
  }
}
