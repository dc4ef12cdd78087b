// io::EpisodeSource: both formats through one interface give what each format's own reader gives
// (metadata, observations, actions, rewards, dones, next_obs), refuse what the format lacks, and
// serve reads from several threads at once (the RoboMimic source's own lock).
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include <atomic>
#include <thread>

#include "cec/core/error.h"
#include "cec/io/episode_source.h"
#include "cec/io/episode_store.h"
#include "cec/io/robomimic.h"
#include "scratch.h"
#include "test_paths.h"

using cec::io::EpisodeArrays;
using cec::io::EpisodeParts;
using cec::io::SourceFormat;

namespace {

std::string write_store(int64_t episodes) {
  const std::string dir = cec::test::fresh_path("tmp_io/source", "store");
  cec::io::EpisodeWriter w(dir);
  for (int64_t k = 0; k < episodes; ++k) {
    const int64_t T = 3 + k;
    cec::io::Episode ep;
    ep.obs["pos"] = torch::arange(T * 2, torch::kFloat32).view({T, 2}) + static_cast<float>(k);
    ep.obs["view"] = (torch::arange(T * 4 * 5 * 3).view({T, 4, 5, 3}) % 200).to(torch::kUInt8);
    ep.actions = torch::arange(T, torch::kInt64) % 4;
    ep.rewards = torch::full({T}, 0.5f * static_cast<float>(k));
    ep.dones = torch::zeros({T}, torch::kBool);
    ep.dones[T - 1] = true;
    ep.info.task = "goal_maze";
    ep.info.difficulty = static_cast<double>(k);
    ep.info.stage_update = 10 * k;
    ep.info.stage_frames = 1000 * k;
    ep.info.episode_return = 0.5 * static_cast<double>(k * T);
    ep.info.success = k % 2 == 1;
    w.append(ep);
  }
  w.close();
  return dir;
}

std::string write_robomimic(int64_t demos) {
  const std::string path = cec::test::fresh_path("tmp_io/source", "demos.hdf5");
  cec::io::RoboMimicWriter w(path, R"({"env_name": "Lift", "env_version": "1.4.1", "type": 1, "env_kwargs": {}})");
  for (int64_t k = 0; k < demos; ++k) {
    const int64_t N = 4 + k;
    cec::io::RoboMimicDemo d;
    d.obs["object"] = torch::arange(N * 3, torch::kFloat64).view({N, 3}) * 0.1 - static_cast<double>(k);
    d.obs["agentview_image"] = ((torch::arange(N * 6 * 6 * 3) + k) % 251).view({N, 6, 6, 3}).to(torch::kUInt8);
    for (const auto& [key, t] : d.obs) d.next_obs[key] = t + 1;
    d.actions = torch::linspace(-1, 1, N * 7, torch::kFloat64).view({N, 7});
    d.rewards = torch::zeros({N}, torch::kFloat64);
    d.rewards[N - 1] = 1.0;
    d.dones = torch::zeros({N}, torch::kInt64);
    d.dones[N - 1] = 1;
    w.add_demo(d);
  }
  w.add_filter_key("better", {"demo_2", "demo_0"});
  w.close();
  return path;
}

}  // namespace

TEST_CASE("episode source: an episode store through the interface equals its reader", "[io][source]") {
  const std::string dir = write_store(3);
  const auto source = cec::io::open_episode_source(dir);
  const cec::io::EpisodeReader reader(dir);
  CHECK(source->format() == SourceFormat::EpisodeStore);
  CHECK(source->path() == dir);
  REQUIRE(source->episodes().size() == 3);
  for (const auto& e : source->episodes()) {
    const auto& info = reader.info(e.index);
    CHECK(e.name == "episode " + std::to_string(info.index));
    CHECK(e.task == info.task);
    CHECK(e.difficulty == info.difficulty);
    CHECK(e.stage == info.stage_update);
    CHECK(e.frames == info.stage_frames);
    CHECK(e.ret == info.episode_return);
    CHECK(e.success == info.success);
    CHECK(e.length == info.length);
    CHECK((source->obs_specs(e.index) == info.obs_specs));
    CHECK((source->action_spec(e.index) == info.action_spec));
    EpisodeParts parts;
    parts.rewards = true;
    const EpisodeArrays a = source->read(e.index, {"pos", "view"}, parts);
    CHECK(a.obs.size() == 2);
    CHECK(torch::equal(a.obs.at("pos"), reader.read_obs(e.index, "pos")));
    CHECK(torch::equal(a.obs.at("view"), reader.read_obs(e.index, "view")));  // as stored: [T,H,W,C]
    CHECK(torch::equal(a.actions, reader.read_actions(e.index)));
    CHECK(torch::equal(a.rewards, reader.read_rewards(e.index)));
    CHECK(torch::equal(a.dones, reader.read_dones(e.index)));
    CHECK_FALSE(source->read(e.index, {"pos"}).rewards.defined());  // only what is asked for
  }
  // What a store has not: filter keys and next observations.
  CHECK_THROWS_WITH(source->filter("train"), Catch::Contains(dir) && Catch::Contains("filter key 'train'") &&
                                                 Catch::Contains("found an episode store"));
  EpisodeParts next;
  next.next_obs = true;
  CHECK_THROWS_AS(source->read(0, {"pos"}, next), cec::InputError);
  CHECK_THROWS_WITH(source->read(0, {"nope"}), Catch::Contains("nope"));
}

TEST_CASE("episode source: a RoboMimic file through the interface equals its reader", "[io][source]") {
  const std::string path = write_robomimic(3);
  const auto source = cec::io::open_episode_source(path);
  const cec::io::RoboMimicReader reader(path);
  CHECK(source->format() == SourceFormat::RoboMimic);
  REQUIRE(source->episodes().size() == 3);
  for (const auto& e : source->episodes()) {
    const auto& d = reader.demos()[static_cast<size_t>(e.index)];
    CHECK(e.name == d.name);
    CHECK(e.stage == d.number);
    CHECK(e.length == d.num_samples);
    CHECK(e.success);
    CHECK((source->obs_specs(e.index) == reader.obs_specs()));
    CHECK(source->action_spec(e.index).shape == std::vector<int64_t>{7});
    EpisodeParts parts;
    parts.rewards = true;
    parts.next_obs = true;
    const EpisodeArrays a = source->read(e.index, {"object", "agentview_image"}, parts);
    const auto demo = reader.read_demo(d.name, {"object", "agentview_image"}, [] {
      cec::io::RoboMimicReadOptions o;
      o.next_obs = true;
      return o;
    }());
    for (const std::string key : {"object", "agentview_image"}) {
      CHECK(torch::equal(a.obs.at(key), demo.obs.at(key)));  // as stored: float64, [N,H,W,C]
      CHECK(torch::equal(a.next_obs.at(key), demo.next_obs.at(key)));
    }
    CHECK(torch::equal(a.actions, demo.actions));
    CHECK(torch::equal(a.rewards, demo.rewards));
    CHECK(torch::equal(a.dones, demo.dones));
  }
  CHECK(source->filter("better") == std::vector<int64_t>{0, 2});
  CHECK_THROWS_AS(source->filter("missing"), cec::InputError);
  CHECK_THROWS_AS(cec::io::open_episode_source(path + ".nothing"), cec::InputError);
}

TEST_CASE("episode source: two threads reading one RoboMimic source get what one thread gets", "[io][source]") {
  const std::string path = write_robomimic(4);
  const auto source = cec::io::open_episode_source(path);
  EpisodeParts parts;
  parts.rewards = true;
  std::vector<EpisodeArrays> want;
  for (int64_t i = 0; i < 4; ++i) want.push_back(source->read(i, {"object", "agentview_image"}, parts));
  std::atomic<int> mismatches{0};
  auto work = [&](int seed) {
    for (int r = 0; r < 40; ++r) {
      const int64_t i = (r * 3 + seed) % 4;
      const EpisodeArrays a = source->read(i, {"object", "agentview_image"}, parts);
      if (!torch::equal(a.obs.at("object"), want[i].obs.at("object")) ||
          !torch::equal(a.obs.at("agentview_image"), want[i].obs.at("agentview_image")) ||
          !torch::equal(a.actions, want[i].actions) || !torch::equal(a.rewards, want[i].rewards))
        ++mismatches;
    }
  };
  std::thread t1(work, 0), t2(work, 1);
  t1.join();
  t2.join();
  CHECK(mismatches.load() == 0);
}
