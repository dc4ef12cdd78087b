// Episode store: round trip of every dtype and shape with metadata, lazy step ranges, the on-disk
// layout (checked with the bare HDF5 API), and crash safety under SIGKILL (forked writers).
#include <catch2/catch.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include "cec/io/episode_store.h"
#include "raw_h5.h"
#include "scratch.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using cec::io::Episode;
using cec::io::EpisodeInfo;
using cec::io::EpisodeReader;
using cec::io::EpisodeWriter;

namespace {

// A deterministic episode: every value follows from (index, step), so a reader can check it
// without the writer's copy.
Episode make_episode(int64_t index, bool discrete, int64_t image_hw = 6, int64_t min_steps = 3) {
  const int64_t T = min_steps + index % 5;
  Episode ep;
  auto steps = torch::arange(T, torch::kFloat64).view({T, 1});
  ep.obs["rgb"] = ((torch::arange(T * image_hw * image_hw * 3).view({T, image_hw, image_hw, 3}) + index * 7) % 256)
                      .to(torch::kUInt8);
  ep.obs["pos"] = (steps * 0.5 + index).expand({T, 4}).to(torch::kFloat32) + torch::arange(4, torch::kFloat32);
  ep.obs["depth"] = (steps / 3.0 - index).to(torch::kFloat64).view({T});
  ep.obs["count"] = torch::arange(T, torch::kInt32) * static_cast<int32_t>(index + 1);
  ep.obs["small"] = (torch::arange(T * 2, torch::kInt16) - 5).view({T, 2}).to(torch::kInt8);
  ep.obs["wide"] = torch::arange(T * 3, torch::kInt16).view({T, 1, 3}) * 300;
  ep.obs["big"] = torch::arange(T, torch::kInt64) * (int64_t{1} << 40);
  ep.obs["flag"] = (torch::arange(T * 2).view({T, 2}) % 3).eq(0);
  if (discrete) {
    ep.actions = (torch::arange(T, torch::kInt64) + index) % 7;
  } else {
    ep.actions = torch::linspace(-1, 1, T * 2, torch::kFloat32).view({T, 2}) * 0.1f * static_cast<float>(index % 3);
  }
  ep.rewards = torch::arange(T, torch::kFloat32) * 0.25f - static_cast<float>(index);
  ep.dones = torch::zeros({T}, torch::kBool);
  ep.dones[T - 1] = true;
  ep.terminal_obs["pos"] = torch::full({1, 4}, 99.0f + static_cast<float>(index));
  EpisodeInfo& i = ep.info;
  i.task = index % 2 ? "goal_maze" : "watermaze";
  i.difficulty = 1.5 * static_cast<double>(index % 3);
  i.stage_update = 10 * index;
  i.stage_frames = 12345678901 + index;
  i.episode_return = ep.rewards.sum().item<double>();
  i.success = index % 3 == 0;
  i.seed = 1000 + index;
  i.extra["agent"] = std::string("ppo-") + std::to_string(index);
  i.extra["temperature"] = 0.25 * static_cast<double>(index);
  i.extra["env_steps"] = int64_t{7} * index;
  return ep;
}

void require_same(const Episode& want, const Episode& got) {
  REQUIRE(got.obs.size() == want.obs.size());
  for (const auto& [k, t] : want.obs) {
    INFO("obs key " << k);
    REQUIRE(got.obs.at(k).scalar_type() == t.scalar_type());
    REQUIRE(got.obs.at(k).sizes() == t.sizes());
    REQUIRE(torch::equal(got.obs.at(k), t));
  }
  REQUIRE(got.actions.scalar_type() == want.actions.scalar_type());
  REQUIRE(torch::equal(got.actions, want.actions));
  REQUIRE(torch::equal(got.rewards, want.rewards));
  REQUIRE(torch::equal(got.dones, want.dones));
  const EpisodeInfo& a = want.info;
  const EpisodeInfo& b = got.info;
  CHECK(b.task == a.task);
  CHECK(b.difficulty == a.difficulty);
  CHECK(b.stage_update == a.stage_update);
  CHECK(b.stage_frames == a.stage_frames);
  CHECK(b.episode_return == Approx(a.episode_return));
  CHECK(b.success == a.success);
  CHECK(b.seed == a.seed);
  CHECK(b.length == want.rewards.size(0));
  CHECK((b.extra == a.extra));
}

}  // namespace

TEST_CASE("episode store round trip keeps every dtype, shape and attribute", "[io][store]") {
  const std::string dir = cec::test::fresh_path("tmp_io", "roundtrip");
  std::vector<Episode> written;
  {
    cec::io::EpisodeWriterOptions o;
    o.segment_episodes = 2;
    o.chunk_bytes = 200;  // several chunks per image dataset
    EpisodeWriter w(dir, o);
    for (int64_t i = 0; i < 5; ++i) {
      written.push_back(make_episode(i, i != 3));
      REQUIRE(w.append(written.back()) == i);
    }
    REQUIRE(w.size() == 5);
  }
  // Two full segments, then the last episode merged on close.
  CHECK(fs::exists(dir + "/seg-00000000-00000001.h5"));
  CHECK(fs::exists(dir + "/seg-00000002-00000003.h5"));
  CHECK(fs::exists(dir + "/seg-00000004-00000004.h5"));
  CHECK_FALSE(fs::exists(dir + "/ep-00000004.h5"));

  EpisodeReader r(dir);
  REQUIRE(r.size() == 5);
  for (int64_t i = 0; i < 5; ++i) {
    INFO("episode " << i);
    const Episode got = r.read(i);
    require_same(written[static_cast<size_t>(i)], got);
    REQUIRE(got.terminal_obs.count("pos"));
    CHECK(torch::equal(got.terminal_obs.at("pos"), written[static_cast<size_t>(i)].terminal_obs.at("pos")));
    // Metadata alone (without data) carries specs.
    const EpisodeInfo& info = r.info(i);
    CHECK(info.obs_specs.at("rgb").dtype == cec::core::DType::kUInt8);
    CHECK(info.obs_specs.at("rgb").shape == std::vector<int64_t>{6, 6, 3});
    CHECK(info.obs_specs.at("wide").shape == std::vector<int64_t>{1, 3});
    CHECK(info.obs_specs.at("depth").shape.empty());
    CHECK(info.action_spec.dtype == (i == 3 ? cec::core::DType::kFloat32 : cec::core::DType::kInt64));
  }
  // Lazy step ranges equal slices of the whole.
  const Episode& e4 = written[4];
  CHECK(torch::equal(r.read_obs(4, "rgb", 2, 5), e4.obs.at("rgb").slice(0, 2, 5)));
  CHECK(torch::equal(r.read_obs(4, "pos", 1), e4.obs.at("pos").slice(0, 1)));
  CHECK(torch::equal(r.read_actions(4, 3, 4), e4.actions.slice(0, 3, 4)));
  CHECK(r.read_obs(4, "rgb", 3, 3).size(0) == 0);
  // Only the chosen keys are loaded.
  CHECK(r.read(2, {"pos"}).obs.size() == 1);

  // Reopening for append continues the numbering and keeps what was there.
  {
    EpisodeWriter w(dir);
    REQUIRE(w.size() == 5);
    written.push_back(make_episode(5, true));
    REQUIRE(w.append(written.back()) == 5);
  }
  EpisodeReader r2(dir);
  REQUIRE(r2.size() == 6);
  require_same(written[5], r2.read(5));
  require_same(written[0], r2.read(0));
}

TEST_CASE("episode store files have the documented HDF5 layout", "[io][store]") {
  const std::string dir = cec::test::fresh_path("tmp_io", "layout");
  {
    EpisodeWriter w(dir);
    w.append(make_episode(0, true, 40));
  }
  const std::string file = dir + "/seg-00000000-00000000.h5";
  REQUIRE(fs::exists(file));
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
  int64_t version = 0;
  hid_t a = H5Aopen(root, "cec_format_version", H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_INT64, &version);
  H5Aclose(a);
  CHECK(version == cec::io::kEpisodeStoreVersion);
  CHECK(raw_h5::links(f, "/") == std::vector<std::string>{"episodes"});
  CHECK(raw_h5::links(f, "/episodes") == std::vector<std::string>{"00000000"});
  CHECK(raw_h5::links(f, "/episodes/00000000") ==
        std::vector<std::string>{"actions", "dones", "obs", "rewards", "terminal_obs"});
  hid_t g = H5Gopen2(f, "/episodes/00000000", H5P_DEFAULT);
  const auto names = raw_h5::attrs(g);
  for (const char* n : {"task", "difficulty", "stage_update", "stage_frames", "return", "success", "length", "seed",
                        "agent", "temperature", "env_steps"}) {
    CHECK(std::find(names.begin(), names.end(), n) != names.end());
  }
  H5Gclose(g);
  // The image dataset is chunked along time and compressed (shuffle + deflate) with checksums.
  hid_t d = H5Dopen2(f, "/episodes/00000000/obs/rgb", H5P_DEFAULT);
  hid_t dcpl = H5Dget_create_plist(d);
  CHECK(H5Pget_layout(dcpl) == H5D_CHUNKED);
  std::vector<H5Z_filter_t> filters;
  for (int i = 0; i < H5Pget_nfilters(dcpl); ++i) {
    unsigned flags = 0;
    size_t n = 0;
    filters.push_back(H5Pget_filter2(dcpl, static_cast<unsigned>(i), &flags, &n, nullptr, 0, nullptr, nullptr));
  }
  CHECK(filters == std::vector<H5Z_filter_t>{H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE, H5Z_FILTER_FLETCHER32});
  hsize_t stored = H5Dget_storage_size(d);
  CHECK(stored < 3 * 40 * 40 * 3);  // compressed below the raw size of the 3 steps
  H5Pclose(dcpl);
  H5Dclose(d);
  CHECK(raw_h5::dims(f, "/episodes/00000000/obs/rgb") == std::vector<hsize_t>{3, 40, 40, 3});
  CHECK(raw_h5::type_of(f, "/episodes/00000000/dones").first == H5T_ENUM);
  H5Gclose(root);
  H5Fclose(f);
}

namespace {

// Child: append episodes forever, reporting each committed index on the pipe, until killed.
[[noreturn]] void writer_child(const std::string& dir, int fd) {
  try {
    cec::io::EpisodeWriterOptions o;
    o.segment_episodes = 3;
    o.fsync = false;  // SIGKILL keeps the page cache; fsync only guards against power loss
    EpisodeWriter w(dir, o);
    for (int64_t i = w.size();; ++i) {
      w.append(make_episode(i, true, 48, 60));
      const int64_t done = i;
      if (::write(fd, &done, sizeof done) != sizeof done) _exit(3);
    }
  } catch (...) {
    _exit(2);
  }
}

}  // namespace

TEST_CASE("a writer killed with SIGKILL leaves every completed episode readable and appendable", "[io][store][crash]") {
  const std::string dir = cec::test::fresh_path("tmp_io", "crash");
  std::mt19937 rng(1234);
  int64_t reported = -1;  // last index a child reported as committed
  int killed_mid_write = 0;  // rounds whose kill left a half-written file behind
  // At least 5 rounds, and more (up to 30) until a kill has landed inside a write: on a loaded
  // machine a kill can fall between two writes by chance.
  for (int round = 0; round < 30 && (round < 5 || killed_mid_write == 0); ++round) {
    INFO("round " << round);
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      ::close(fds[0]);
      writer_child(dir, fds[1]);
    }
    ::close(fds[1]);
    // Let it commit a few episodes, then kill it at a random moment of the next one (inside an
    // episode write, a rename or a segment merge): uniform over one episode's period as measured
    // between the last two reports, so that the kills cover the child's cycle at any speed (a
    // sanitizer build makes building an episode several times slower than writing it).
    const int wait_for = 2 + static_cast<int>(rng() % 4);
    auto last = std::chrono::steady_clock::now(), before_last = last;
    for (int k = 0; k < wait_for; ++k) {
      int64_t idx = -1;
      REQUIRE(::read(fds[0], &idx, sizeof idx) == sizeof idx);
      reported = idx;
      before_last = last;
      last = std::chrono::steady_clock::now();
    }
    const auto period_us = std::chrono::duration_cast<std::chrono::microseconds>(last - before_last).count();
    std::this_thread::sleep_for(std::chrono::microseconds(rng() % static_cast<uint64_t>(std::max<int64_t>(period_us, 1))));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    REQUIRE(WIFSIGNALED(status));
    int64_t idx = -1;
    while (::read(fds[0], &idx, sizeof idx) == sizeof idx) reported = idx;
    ::close(fds[0]);
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() == ".tmp") {
        ++killed_mid_write;
        break;
      }
    }

    EpisodeReader r(dir);
    // Everything reported is there; at most one more (committed, killed before reporting).
    REQUIRE(r.size() >= reported + 1);
    REQUIRE(r.size() <= reported + 2);
    for (int64_t i = 0; i < r.size(); ++i) {
      INFO("episode " << i);
      require_same(make_episode(i, true, 48, 60), r.read(i));
    }
    reported = r.size() - 1;
  }
  // The kills did land inside writes (a child spends nearly all its time writing).
  CHECK(killed_mid_write >= 1);
  // A normal writer resumes after the last killed one.
  const int64_t before = reported + 1;
  {
    EpisodeWriter w(dir);
    REQUIRE(w.size() == before);
    REQUIRE(w.append(make_episode(before, true, 48, 60)) == before);
  }
  EpisodeReader r(dir);
  REQUIRE(r.size() == before + 1);
  require_same(make_episode(before, true, 48, 60), r.read(before));
  for (const auto& entry : fs::directory_iterator(dir)) {
    CHECK(entry.path().extension() != ".tmp");
  }
}

TEST_CASE("a second writer on the same store is refused", "[io][store]") {
  const std::string dir = cec::test::fresh_path("tmp_io", "twowriters");
  EpisodeWriter a(dir);
  CHECK_THROWS_WITH(EpisodeWriter(dir), Catch::Contains("another writer"));
}
