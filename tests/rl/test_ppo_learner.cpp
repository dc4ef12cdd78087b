// PPO runs end to end on tiny maze settings: what is recorded (complete episodes, monotone
// stages, replayable from their seeds), curriculum levels and their policies, exact resume after
// SIGKILL (a child process, killed mid-run), and the policy file.
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "cec/core/error.h"
#include "cec/io/episode_store.h"
#include "cec/rl/learning_curve.h"
#include "cec/rl/ppo_learner.h"
#include "envs/maze/maze_env.h"
#include "rl_fixtures.h"
#include "scratch.h"
#include "test_paths.h"

using namespace cec::rl;
namespace fs = std::filesystem;

namespace {

int64_t extra_int(const cec::io::EpisodeInfo& info, const std::string& key) {
  return std::get<int64_t>(info.extra.at(key));
}

}  // namespace

TEST_CASE("PPO records every finished episode, complete, with monotone stages", "[rl][ppo]") {
  const auto o = cec::test::tiny_ppo_options();
  const std::string dir = cec::test::fresh_dir("tests/rl_scratch", "record");
  PpoLearner learner(o, dir, "test");
  learner.run(false);
  cec::io::EpisodeReader store(dir + "/episodes");
  int64_t played = 0;
  for (const auto& s : learner.history()) played += s.episodes;
  REQUIRE(played > 0);
  CHECK(store.size() == played);  // every episode that ended while learning, no more, no less
  int64_t last_update = 0, last_frames = 0;
  auto maze = cec::envs::maze::make_env(o.env, "test");
  for (int64_t i = 0; i < store.size(); ++i) {
    const auto& info = store.info(i);
    CHECK(info.stage_update >= last_update);
    CHECK(info.stage_frames >= last_frames);
    CHECK(info.stage_frames <= info.stage_update * 64 + 64);  // frames seen when it ended
    last_update = info.stage_update, last_frames = info.stage_frames;
    CHECK(info.task == "goal_maze");
    CHECK(info.difficulty == 2.0);
    const auto ep = store.read(i);
    const int64_t T = ep.actions.size(0);
    CHECK(T == info.length);
    CHECK(ep.obs.at("symbolic").size(0) == T);
    CHECK(ep.dones[T - 1].item<bool>());
    CHECK(ep.dones.sum().item<int64_t>() == 1);
    CHECK(ep.rewards.sum().item<double>() == Approx(info.episode_return));
    // Complete: the episode ended by success or at the horizon, never cut short.
    CHECK((info.success || T == o.env.horizon));
    // And it is exactly what the env plays from the recorded seed and actions.
    cec::envs::EpisodeConfig c;
    c.seed = static_cast<uint64_t>(info.seed);
    c.difficulty = info.difficulty;
    const auto& o0 = maze->reset(c);
    const int f = maze->spec().field("symbolic");
    auto same_obs = [&](const cec::envs::Observation& ob, int64_t t) {
      const auto rec = ep.obs.at("symbolic")[t].contiguous();
      return std::memcmp(rec.data_ptr<uint8_t>(), ob.data(f), rec.numel()) == 0;
    };
    CHECK(same_obs(o0, 0));
    bool success = false;
    for (int64_t t = 0; t < T; ++t) {
      const auto r = maze->step(ep.actions[t].item<int64_t>());
      CHECK(r.done == (t == T - 1));
      CHECK(r.reward == Approx(ep.rewards[t].item<float>()));
      if (t + 1 < T) CHECK(same_obs(*r.obs, t + 1));
      success = r.success;
    }
    CHECK(success == info.success);
  }
  CHECK(fs::exists(dir + "/learning_curve.png"));
  CHECK(fs::exists(dir + "/policy_final.pt"));
  // A second run into the same folder without --resume is refused.
  PpoLearner again(o, dir, "test");
  CHECK_THROWS_AS(again.run(false), cec::InputError);
}

TEST_CASE("Curriculum PPO trains its levels in order, each from the previous level's agent, and saves each",
          "[rl][ppo]") {
  auto o = cec::test::tiny_ppo_options();
  o.levels = {1, 2, 3};
  o.frames_per_level = {128, 128, 192};
  const std::string dir = cec::test::fresh_dir("tests/rl_scratch", "curriculum");
  PpoLearner learner(o, dir, "test");
  learner.run(false);
  cec::io::EpisodeReader store(dir + "/episodes");
  REQUIRE(store.size() > 0);
  double last_difficulty = 0;
  std::set<double> seen;
  for (const auto& info : store.episodes()) {
    CHECK(info.difficulty >= last_difficulty);  // levels in order
    last_difficulty = info.difficulty;
    seen.insert(info.difficulty);
  }
  CHECK(seen == std::set<double>{1, 2, 3});
  for (int l = 0; l < 3; ++l) {
    auto p = PpoPolicy::load(dir + "/policy_level" + std::to_string(l) + ".pt");
    CHECK(p.arch().difficulty == o.levels[l]);
  }
  // Each level starts from the previous level's agent: a level's few updates move the weights far
  // less from the previous level's than a fresh initialisation is from them (a learner built with
  // another seed, not run).
  auto distance = [](const PpoPolicy& a, const PpoPolicy& b) {
    double d = 0;
    auto pa = a.net()->parameters(), pb = b.net()->parameters();
    for (size_t i = 0; i < pa.size(); ++i) d += (pa[i] - pb[i]).pow(2).sum().item<double>();
    return std::sqrt(d);
  };
  auto other_seed = o;
  other_seed.seed = o.seed + 77;
  PpoLearner fresh(other_seed, cec::test::fresh_dir("tests/rl_scratch", "curriculum_fresh"), "test");
  for (int l = 1; l < 3; ++l) {
    const auto prev = PpoPolicy::load(dir + "/policy_level" + std::to_string(l - 1) + ".pt");
    const auto cur = PpoPolicy::load(dir + "/policy_level" + std::to_string(l) + ".pt");
    INFO("level " << l << ": moved " << distance(cur, prev) << ", fresh init " << distance(fresh.policy(), prev));
    CHECK(distance(cur, prev) > 0);
    CHECK(distance(cur, prev) < 0.2 * distance(fresh.policy(), prev));
  }
  // The final policy equals the last level's.
  auto last = PpoPolicy::load(dir + "/policy_level2.pt");
  auto fin = PpoPolicy::load(dir + "/policy_final.pt");
  auto pa = last.net()->parameters(), pb = fin.net()->parameters();
  REQUIRE(pa.size() == pb.size());
  for (size_t i = 0; i < pa.size(); ++i) CHECK(torch::equal(pa[i], pb[i]));
  CHECK(learner.history().back().frames == 128 + 128 + 192);
}

TEST_CASE("PpoPolicy file round trip acts identically, bad files are input errors", "[rl][ppo]") {
  const auto o = cec::test::tiny_ppo_options();
  const std::string dir = cec::test::fresh_dir("tests/rl_scratch", "policy");
  PpoLearner learner(o, dir, "test");
  const std::string path = dir + "/p.pt";
  learner.policy().save(path);
  auto loaded = PpoPolicy::load(path);
  CHECK(loaded.arch().obs_shape == learner.policy().arch().obs_shape);
  auto obs = torch::randint(0, 2, {3, loaded.arch().obs_shape[0], loaded.arch().obs_shape[1],
                                   loaded.arch().obs_shape[2]}).to(torch::kUInt8);
  auto h = loaded.initial_state(3);
  auto first = torch::tensor({true, true, false});
  auto a = loaded.act(obs, h, first, true);
  auto b = learner.policy().act(obs, h, first, true);
  CHECK(torch::equal(a.actions_n, b.actions_n));
  CHECK(torch::allclose(a.logits_na, b.logits_na));
  CHECK_THROWS_AS(loaded.act(obs.slice(1, 0, 1), h, first, true), cec::InputError);
  CHECK_THROWS_AS(PpoPolicy::load(dir + "/missing.pt"), cec::InputError);
  { std::ofstream(dir + "/junk.pt") << "not a policy"; }
  CHECK_THROWS_AS(PpoPolicy::load(dir + "/junk.pt"), cec::InputError);
  // A version-1 file (raw symbolic planes) is refused with the reason, not run with new semantics.
  {
    torch::serialize::OutputArchive ar;
    ar.write("format", c10::IValue(std::string("cec-ppo-policy")));
    ar.write("version", c10::IValue(int64_t{1}));
    ar.save_to(dir + "/v1.pt");
  }
  CHECK_THROWS_WITH(PpoPolicy::load(dir + "/v1.pt"), Catch::Contains("v1.pt") && Catch::Contains("version") &&
                                                         Catch::Contains("raw symbolic planes") &&
                                                         Catch::Contains("retrain"));
}

TEST_CASE("Bad PPO options are input errors naming the key", "[rl][ppo]") {
  auto o = cec::test::tiny_ppo_options();
  o.bptt = 5;
  CHECK_THROWS_WITH(validate(o, "cfg.yaml"), Catch::Contains("bptt"));
  o = cec::test::tiny_ppo_options();
  o.levels = {1, 2};
  o.frames_per_level = {100};
  CHECK_THROWS_WITH(validate(o, "cfg.yaml"), Catch::Contains("frames_per_level"));
  o = cec::test::tiny_ppo_options();
  o.env.observation = cec::envs::maze::ObservationMode::kRgbSymbolic;
  CHECK_THROWS_WITH(validate(o, "cfg.yaml"), Catch::Contains("env.observation"));
  o = cec::test::tiny_ppo_options();
  o.levels = {2, 99};
  o.frames_per_level = {10, 10};
  CHECK_THROWS_AS(validate(o, "cfg.yaml"), cec::InputError);
}

// Child side of the kill/resume test: run (or resume) the tiny run in $CEC_PPO_CHILD_DIR.
TEST_CASE("ppo child run", "[.ppo_child]") {
  const char* dir = std::getenv("CEC_PPO_CHILD_DIR");
  REQUIRE(dir != nullptr);
  auto o = cec::test::tiny_ppo_options();
  o.total_frames = 64 * 30;
  o.checkpoint_every = 3;
  PpoLearner learner(o, dir, "test");
  learner.run(std::getenv("CEC_PPO_CHILD_RESUME") != nullptr);
}

namespace {
pid_t spawn_child(const std::string& dir, bool resume) {
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("CEC_PPO_CHILD_DIR", dir.c_str(), 1);
    if (resume) setenv("CEC_PPO_CHILD_RESUME", "1", 1);
    execl("/proc/self/exe", "test_rl", "ppo child run", "--out", "/dev/null", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}
int wait_child(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
struct Key {
  int64_t env, k, seed, length, stage_update;
  double ret;
  bool operator==(const Key& o) const {
    return env == o.env && k == o.k && seed == o.seed && length == o.length && stage_update == o.stage_update &&
           ret == o.ret;
  }
};
std::vector<Key> keys(const std::string& dir) {
  cec::io::EpisodeReader r(dir + "/episodes");
  std::vector<Key> out;
  for (const auto& i : r.episodes())
    out.push_back({extra_int(i, "env"), extra_int(i, "env_episode"), i.seed, i.length, i.stage_update, i.episode_return});
  return out;
}
}  // namespace

TEST_CASE("A PPO run killed with SIGKILL and resumed records no episode missing or twice", "[rl][ppo][resume]") {
  const std::string ref = cec::test::fresh_dir("tests/rl_scratch", "resume_ref"), run = cec::test::fresh_dir("tests/rl_scratch", "resume_kill");
  REQUIRE(wait_child(spawn_child(ref, false)) == 0);
  const auto expected = keys(ref);
  REQUIRE(expected.size() > 20);
  // Kill at several moments: the first kill lands after a few checkpoints and episodes.
  const pid_t pid = spawn_child(run, false);
  for (int i = 0; i < 400; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (cec::io::is_episode_store(run + "/episodes") && cec::io::EpisodeReader(run + "/episodes").size() >= 15) break;
  }
  kill(pid, SIGKILL);
  wait_child(pid);
  const auto partial = keys(run);
  INFO("episodes at the kill: " << partial.size());
  CHECK(partial.size() < expected.size());
  REQUIRE(wait_child(spawn_child(run, true)) == 0);
  const auto got = keys(run);
  REQUIRE(got.size() == expected.size());
  for (size_t i = 0; i < got.size(); ++i) CHECK(got[i] == expected[i]);
  // The learner ends with the same parameters as the uninterrupted run.
  auto a = PpoPolicy::load(ref + "/policy_final.pt"), b = PpoPolicy::load(run + "/policy_final.pt");
  auto pa = a.net()->parameters(), pb = b.net()->parameters();
  for (size_t i = 0; i < pa.size(); ++i) CHECK(torch::equal(pa[i], pb[i]));
  // The update history crosses the kill in the checkpoint: metrics.csv is the uninterrupted run's
  // but for the wall-clock fps column (the last).
  const auto ha = read_metrics_csv(ref + "/metrics.csv"), hb = read_metrics_csv(run + "/metrics.csv");
  REQUIRE(ha.size() == hb.size());
  for (size_t i = 0; i < ha.size(); ++i) {
    auto va = ha[i].values(), vb = hb[i].values();
    va.back() = vb.back() = 0;
    INFO("update " << ha[i].update);
    CHECK(va == vb);
  }
}

// The quickstart builds its two source agents on two threads at once; the initial weights must be
// those of each run's seed whatever the interleaving (they come from the process-wide generator).
TEST_CASE("PPO learners built on two threads at once get their seeds' weights", "[rl][ppo]") {
  auto flat = [](PpoLearner& l) {
    std::vector<torch::Tensor> ps;
    for (const auto& p : l.policy().net()->parameters()) ps.push_back(p.detach().flatten());
    return torch::cat(ps);
  };
  PpoOptions a = cec::test::tiny_ppo_options(), b = cec::test::tiny_ppo_options();
  a.record = b.record = false;
  b.seed = a.seed + 1;
  const std::string dir = std::string(CEC_BINARY_DIR) + "/tests/rl_scratch/threads";
  torch::Tensor want_a, want_b;
  {
    PpoLearner la(a, dir + "/a", "test");
    want_a = flat(la);
    PpoLearner lb(b, dir + "/b", "test");
    want_b = flat(lb);
  }
  REQUIRE_FALSE(torch::equal(want_a, want_b));
  for (int round = 0; round < 8; ++round) {
    torch::Tensor got_a, got_b;
    std::thread t([&] {
      PpoLearner lb(b, dir + "/b", "test");
      got_b = flat(lb);
    });
    {
      PpoLearner la(a, dir + "/a", "test");
      got_a = flat(la);
    }
    t.join();
    INFO("round " << round);
    CHECK(torch::equal(got_a, want_a));
    CHECK(torch::equal(got_b, want_b));
  }
}
