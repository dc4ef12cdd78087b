// The maze experiment over two training seeds at toy size, end to end through the CLI: one folder
// per replicate, summaries tagged with their seed, the table over seeds whose cells are the mean
// of the per-seed summaries (recomputed here from the files), the paired-difference and quarter
// tables, both charts, and `cec report` averaging the same seeds.
#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>
#include <nlohmann/json.hpp>

#include "../cli_run.h"
#include "../scratch.h"
#include "cec/core/fs.h"

namespace fs = std::filesystem;

TEST_CASE("quickstart over two seeds: replicates, the table over seeds, paired differences, cec report", "[cli]") {
  const std::string out = cec::test::fresh_dir("experiment", "seeded");
  const std::string toy =
      " seeds=[0,1] methods=[lp,lp_no_cross,lp_no_cross_kept,rl_oracle] lp_frames=2048 td_frames_per_level=1024"
      " ppo.num_envs=4 ppo.rollout=64 ppo.bptt=16 ppo.minibatches=2 ppo.checkpoint_every=1000 env.horizon=16"
      " lp_episodes=24 lp_sequence_episodes=3 bc_episodes=6 train.steps=3 train.total_steps=3 train.warmup_steps=1"
      " train.checkpoint_every=3 train.log_every=1 loader.chunk_len=32 loader.max_chunks=2 loader.batch_size=2"
      " policy.txl.context_len=32 policy.txl.memory_size=64 eval.runs=2 eval.batch=2"
      " eval.sequencing.test_episodes=4";
  const auto r = cec::test::cec_cli("quickstart out=" + out + toy);
  INFO(r.output);
  REQUIRE(r.code == 0);
  for (const char* seed : {"seed_0", "seed_1"})
    for (const char* f : {"ppo_lp/policy_final.pt", "cec_lp/config.yaml", "eval_lp/summary.json", "report.md"})
      CHECK(fs::exists(fs::path(out) / seed / f));
  // Replicate 1's seeds are moved by 1000.
  CHECK_THAT(cec::core::read_text(out + "/seed_1/ppo_lp/config.yaml"), Catch::Contains("seed: 1000"));
  // Each summary names its training seed; the table's cell is the mean of the two seeds' scores.
  double sum = 0;
  for (int s = 0; s < 2; ++s) {
    const auto j = nlohmann::json::parse(cec::core::read_text(out + "/seed_" + std::to_string(s) + "/eval_rl_oracle/summary.json"));
    CHECK(j["training_seed"] == s);
    sum += j["paper_score_mean"].get<double>();
  }
  char cell[64];
  std::snprintf(cell, sizeof cell, "| RL oracle | %.1f [", 100 * sum / 2);
  const std::string report = cec::core::read_text(out + "/report.md");
  CHECK_THAT(report, Catch::Contains(cell) && Catch::Contains("Training seeds: 0, 1 (2)") &&
                         Catch::Contains("Sequence layout: release"));
  CHECK_THAT(report, Catch::Contains("| Ours (LP) − Ours (LP) w/o cross-episodic attention |") &&
                         Catch::Contains("| Ours (LP) − Ours (LP) w/o cross-episodic attention, memory kept |"));
  CHECK_THAT(report, Catch::Contains("Plain success by quarter of the test run"));
  CHECK(fs::exists(out + "/success.png"));
  CHECK(fs::exists(out + "/incontext.png"));
  // cec report over the two seeds' evaluations of one row averages them the same way.
  const auto rep = cec::test::cec_cli("report " + out + "/seed_0/eval_rl_oracle " + out + "/seed_1/eval_rl_oracle");
  INFO(rep.output);
  REQUIRE(rep.code == 0);
  std::snprintf(cell, sizeof cell, "| RL oracle | %.1f [", 100 * sum / 2);
  CHECK_THAT(rep.output, Catch::Contains(cell) && Catch::Contains("(2 seeds)"));
}

TEST_CASE("positive control at toy size: the explorer's worlds as training sequences, no PPO, one world per test run",
          "[cli]") {
  const std::string out = cec::test::fresh_dir("experiment", "explorer");
  const std::string toy =
      " seeds=[0] methods=[lp,lp_no_cross] lp_source=explorer explorer.worlds=4 explorer.episodes_per_world=3"
      " explorer.noise_start=0.3 lp_sequence_episodes=3 env.symbolic_view=occluded env.world_episodes=0 env.horizon=16"
      " train.steps=3 train.total_steps=3 train.warmup_steps=1 train.checkpoint_every=3 train.log_every=1"
      " loader.chunk_len=32 loader.max_chunks=2 loader.batch_size=2 policy.txl.context_len=32"
      " policy.txl.memory_size=64 eval.runs=2 eval.batch=2 eval.sequencing.test_episodes=4";
  const auto check = cec::test::cec_cli("quickstart --check out=" + out + toy);
  INFO(check.output);
  REQUIRE(check.code == 0);
  CHECK_THAT(check.output, Catch::Contains("explorer_lp") && Catch::Contains("no PPO"));
  const auto r = cec::test::cec_cli("quickstart out=" + out + toy);
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK_FALSE(fs::exists(out + "/seed_0/ppo_lp"));
  CHECK_FALSE(fs::exists(out + "/seed_0/ppo_td"));
  CHECK(fs::exists(out + "/seed_0/eval_lp/summary.json"));
  CHECK(fs::exists(out + "/seed_0/eval_lp_no_cross/summary.json"));
  const std::string report = cec::core::read_text(out + "/report.md");
  CHECK_THAT(report, Catch::Contains("train levels unused (the exploring demonstrator plays the test level)"));
  CHECK_THAT(report, Catch::Contains("Exploring demonstrator") && Catch::Contains("| episode of the world | 1 | 2 | 3 |"));
  // The held-out NLL by episode of a sequence, from each run's val_loss_by_episode.csv.
  CHECK_THAT(report, Catch::Contains("| Held-out NLL by episode of a training sequence") &&
                         Catch::Contains("| cec_lp |") && Catch::Contains("| cec_lp_no_cross_episodic |"));
  CHECK_THAT(cec::core::read_text(out + "/seed_0/cec_lp/val_loss_by_episode.csv"),
             Catch::StartsWith("episode,steps,val_loss,step\n0,"));
  // Every training sequence is one world's three episodes, in order (the store holds world w's
  // episodes at indices 3w .. 3w + 2); the fourth world is held out for validation.
  const auto seq = cec::test::cec_cli("dataset sequences " + out + "/seed_0/cec_lp/config.yaml --count 12 --json");
  INFO(seq.output);
  REQUIRE(seq.code == 0);
  int lines = 0;
  std::istringstream in(seq.output);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] != '{') continue;
    const auto j = nlohmann::json::parse(line);
    const auto& eps = j["episodes"];
    REQUIRE(eps.size() == 3);
    const int64_t first = eps[0]["index"].get<int64_t>();
    CHECK(first % 3 == 0);
    CHECK(first / 3 < 3);
    for (int k = 0; k < 3; ++k) CHECK(eps[k]["index"].get<int64_t>() == first + k);
    ++lines;
  }
  CHECK(lines == 12);
  // With a demonstration prompt: the same trained runs, every test run opened by one episode of the
  // demonstrator (recorded, not scored).
  const auto prompted = cec::test::cec_cli("quickstart out=" + out + toy + " eval.prompt_episodes=1");
  INFO(prompted.output);
  REQUIRE(prompted.code == 0);
  CHECK_THAT(cec::core::read_text(out + "/report.md"), Catch::Contains("Demonstration prompt: every test run starts with 1"));
  const std::string csv = cec::core::read_text(out + "/seed_0/eval_lp/episodes.csv");
  CHECK_THAT(csv, Catch::Contains("\n0,0,4,0,0,") && Catch::Contains("\n0,0,4,1,1,") && Catch::Contains("\n0,0,4,4,1,"));
  CHECK_THAT(csv, !Catch::Contains("\n0,0,4,5,"));
  // The positive control refuses rows that need PPO.
  const auto bad = cec::test::cec_cli("quickstart --check out=" + out + toy + " methods=[lp,td_fixed]");
  CHECK(bad.code != 0);
  CHECK_THAT(bad.output, Catch::Contains("methods") && Catch::Contains("lp_source: explorer") &&
                             Catch::Contains("td_fixed"));
}
