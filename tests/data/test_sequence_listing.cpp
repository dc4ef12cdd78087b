// `cec dataset sequences`: the listed sequences are the ones training gets (checked against the
// steps of the built batches), the release's learning-progress layout lists windows of consecutive
// even picks (hand-computed), and the command prints them as text and JSON.
#include <catch2/catch.hpp>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "../cli_run.h"
#include "../curricula/fixtures.h"
#include "cec/data/sequence_listing.h"

using namespace cec::data;
using cec::testing::TempDir;

namespace {

// 20 episodes of one PPO run at difficulty 4: episode i has tag i, learning stage i, 2 + i % 3 steps,
// success on even i.
void write_run(const std::string& path) {
  std::vector<cec::io::Episode> eps;
  for (int i = 0; i < 20; ++i) eps.push_back(cec::testing::tagged_episode(i, 2 + i % 3, "goal_maze", 4, i, i % 2 == 0));
  cec::testing::write_store(path, eps);
}

// The release's learning-progress layout: one level of 10 evenly spaced picks, 3 consecutive.
DataOptions lp_release(const std::string& store) {
  DataOptions o;
  o.curriculum.name = "lp";
  o.curriculum.sources = {store};
  cec::curricula::LevelSpec s;
  s.name = "learning progress";
  s.pick = "even";
  s.count = 10;
  o.curriculum.levels = {s};
  o.loader.chunk_len = 64;
  o.loader.batch_size = 2;
  o.loader.c_min = 3;
  o.loader.c_max = 3;
  o.loader.consecutive = true;
  o.loader.seed = 5;
  o.loader.threads = 0;
  return o;
}

}  // namespace

TEST_CASE("listed sequences: windows of consecutive even picks, the episodes the batches hold") {
  TempDir dir;
  write_run(dir / "store");
  const auto loader = make_loader(lp_release(dir / "store"), "test");
  // Even picks of 20 (first and last included): round(i * 19 / 9) = 0 2 4 6 8 11 13 15 17 19.
  const std::vector<int64_t> picks{0, 2, 4, 6, 8, 11, 13, 15, 17, 19};
  const auto seqs = list_sequences(*loader, 6);
  REQUIRE(seqs.size() == 6);
  std::set<int64_t> starts;
  for (size_t k = 0; k < seqs.size(); ++k) {
    const auto& s = seqs[k];
    CHECK(s.batch == static_cast<int64_t>(k / 2));
    CHECK(s.row == static_cast<int64_t>(k % 2));
    REQUIRE(s.episodes.size() == 3);
    const auto at = std::find(picks.begin(), picks.end(), s.episodes[0].index);
    REQUIRE(at != picks.end());
    REQUIRE(at + 3 <= picks.end());  // the window fits
    starts.insert(at - picks.begin());
    int64_t steps = 0;
    for (size_t j = 0; j < 3; ++j) {
      const auto& e = s.episodes[j];
      CHECK(e.index == *(at + static_cast<long>(j)));
      CHECK(e.stage == e.index);
      CHECK(e.length == 2 + e.index % 3);
      CHECK(e.success == (e.index % 2 == 0));
      CHECK(e.difficulty == 4);
      CHECK(e.level == 0);
      CHECK(e.level_name == "learning progress");
      steps += e.length;
    }
    CHECK(s.steps() == steps);
    // The batch training builds holds exactly these episodes, in this order (obs pos[..., 0] is
    // the episode's tag, its index in this store).
    const Batch batch = loader->make_batch(s.batch);
    std::vector<int64_t> tags;
    const auto pos = batch.obs.at("pos")[s.row];
    const auto mask = batch.mask[s.row];
    for (int64_t t = 0; t < batch.steps(); ++t) {
      if (!mask[t].item<bool>()) continue;
      const auto tag = static_cast<int64_t>(pos[t][0].item<float>());
      if (tags.empty() || tags.back() != tag) tags.push_back(tag);
    }
    CHECK(tags == std::vector<int64_t>{s.episodes[0].index, s.episodes[1].index, s.episodes[2].index});
  }
  CHECK(starts.size() > 1);  // windows start at different stages
  // Text and JSON carry the same episodes.
  const std::string text = sequences_text(seqs);
  CHECK(std::count(text.begin(), text.end(), '\n') == 6);
  CHECK_THAT(text, Catch::StartsWith("seq 0 (batch 0, row 0): 3 episodes, "));
  const std::string json = sequences_json_lines(seqs);
  std::istringstream lines(json);
  std::string line;
  for (size_t k = 0; std::getline(lines, line); ++k) {
    const auto j = nlohmann::json::parse(line);
    CHECK(j["sequence"] == k);
    REQUIRE(j["episodes"].size() == 3);
    CHECK(j["episodes"][0]["index"] == seqs[k].episodes[0].index);
    CHECK(j["episodes"][2]["stage"] == seqs[k].episodes[2].stage);
    CHECK(j["episodes"][1]["source"] == seqs[k].episodes[1].source);
  }
}

TEST_CASE("cec dataset sequences: a training config's sequences, text and --json, baselines refused", "[cli]") {
  TempDir dir;
  write_run(dir / "store");
  const std::string cfg = dir / "train.yaml";
  std::ofstream(cfg) << "name: t\npreset: maze\npolicy: {observations: [{key: pos, shape: [2], dtype: float32}]}\n"
                        "data:\n  curriculum:\n    data_dir: " << dir.path << "\n    sources: [store]\n"
                        "    levels: [{name: lp, pick: even, count: 10}]\n"
                        "  loader: {batch_size: 2, c_min: 3, c_max: 3, consecutive: true, obs_keys: [pos]}\n";
  const auto r = cec::test::cec_cli("dataset sequences " + cfg + " --count 4");
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 4);
  CHECK_THAT(r.output, Catch::Contains("seq 3 (batch 1, row 1): 3 episodes") && Catch::Contains("/store | L1 #"));
  const auto j = cec::test::cec_cli("dataset sequences " + cfg + " --count 2 --json loader.seed=1 data.loader.seed=9");
  INFO(j.output);
  // loader.seed is no key of a train config: refused; data.loader.seed is.
  CHECK(j.code != 0);
  const auto ok = cec::test::cec_cli("dataset sequences " + cfg + " --count 2 --json data.loader.seed=9");
  REQUIRE(ok.code == 0);
  const auto first = nlohmann::json::parse(ok.output.substr(0, ok.output.find('\n')));
  CHECK(first["episodes"].size() == 3);
  const auto dt = cec::test::cec_cli("dataset sequences " + cfg + " method=dt");
  CHECK(dt.code != 0);
  CHECK_THAT(dt.output, Catch::Contains("method") && Catch::Contains("'dt'"));
}
