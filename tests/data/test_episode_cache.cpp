// The loader's byte-bounded LRU cache (cec/data/episode_cache.h): eviction order worked out by hand,
// the same against a reference LRU model written here over a long random sequence, oversize and
// disabled caching, clear, and the path where another caller loaded the episode meanwhile. The
// loader staying within its bound is in test_sequence_loader.cpp.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <list>
#include <map>
#include <thread>

#include "cec/core/rng.h"
#include "cec/data/episode_cache.h"

using cec::data::EpisodeCache;
using cec::data::EpisodeSteps;

namespace {

// An episode of T steps holding 8 * T bytes (int64 actions), its actions all equal to `tag`.
EpisodeSteps steps(int64_t T, int64_t tag = 0) {
  EpisodeSteps s;
  s.length = T;
  s.actions = torch::full({T}, tag, torch::kInt64);
  return s;
}

// get() that counts the loads of each key.
struct Counting {
  EpisodeCache& cache;
  std::map<EpisodeCache::Key, int> loads;
  std::shared_ptr<const EpisodeSteps> get(EpisodeCache::Key key, int64_t T) {
    return cache.get(key, [&, key, T] {
      ++loads[key];
      return steps(T, key.second);
    });
  }
};

}  // namespace

TEST_CASE("episode cache: least recently used first, several at once, worked by hand", "[episode_cache]") {
  EpisodeCache cache(100);
  Counting c{cache};
  const EpisodeCache::Key A{0, 0}, B{0, 1}, C{0, 2}, D{1, 0}, E{1, 1}, F{1, 2}, G{2, 0};
  c.get(A, 3);  // 24 bytes
  c.get(B, 4);  // 32
  c.get(C, 5);  // 40: 96 held; recency C B A
  CHECK(cache.bytes() == 96);
  CHECK(cache.entries() == 3);
  c.get(A, 3);  // hit: A C B
  CHECK(c.loads[A] == 1);
  c.get(D, 2);  // 16: 112 > 100, B goes: D A C, 80 bytes
  CHECK(cache.bytes() == 80);
  c.get(E, 6);  // 48: 128 > 100, C goes: E D A, 88 bytes
  CHECK(cache.bytes() == 88);
  CHECK(cache.entries() == 3);
  c.get(F, 10);  // 80: A (24), then D (16), then E (48) go: F alone, 80 bytes
  CHECK(cache.bytes() == 80);
  CHECK(cache.entries() == 1);
  const auto g = c.get(G, 13);  // 104 > capacity: handed out, never cached, F stays
  CHECK(g->length == 13);
  CHECK(cache.bytes() == 80);
  CHECK(cache.entries() == 1);
  CHECK(cache.peak_bytes() == 96);
  // Probing: F is held; the others were evicted (or never held) and load again.
  c.get(F, 10);
  CHECK(c.loads[F] == 1);
  for (const auto& key : {A, B, C, D, E, G}) CHECK(c.loads[key] == 1);
  c.get(B, 4);  // 80 + 32 > 100: F goes
  CHECK(c.loads[B] == 2);
  CHECK(cache.bytes() == 32);
  c.get(F, 10);
  CHECK(c.loads[F] == 2);
  CHECK(cache.hits() == 2);    // A, F
  CHECK(cache.misses() == 9);  // A B C D E F G, B, F
}

TEST_CASE("episode cache: agrees with a reference LRU model over a random sequence", "[episode_cache]") {
  const int64_t capacity = 200;
  EpisodeCache cache(capacity);
  cec::core::Rng rng(9);
  std::map<EpisodeCache::Key, int64_t> size;  // bytes of each key's episode, fixed per key
  for (int f = 0; f < 2; ++f)
    for (int64_t e = 0; e < 8; ++e) size[{f, e}] = 8 * rng.uniform_int(1, 12);
  size[{1, 7}] = 8 * 30;  // one episode larger than the cache
  std::list<EpisodeCache::Key> model;  // front = most recently used
  int64_t model_bytes = 0, model_peak = 0, model_hits = 0;
  for (int step = 0; step < 2000; ++step) {
    const EpisodeCache::Key key{static_cast<int>(rng.uniform_int(0, 1)), rng.uniform_int(0, 7)};
    bool loaded = false;
    const auto got = cache.get(key, [&] {
      loaded = true;
      return steps(size[key] / 8, key.first * 100 + key.second);
    });
    // The model: a hit moves the key to the front; a miss inserts it there when it fits, after
    // dropping keys from the back until it does.
    const auto it = std::find(model.begin(), model.end(), key);
    const bool hit = it != model.end();
    if (hit) {
      model.erase(it);
      model.push_front(key);
      ++model_hits;
    } else if (size[key] <= capacity) {
      while (model_bytes + size[key] > capacity) {
        model_bytes -= size[model.back()];
        model.pop_back();
      }
      model.push_front(key);
      model_bytes += size[key];
      model_peak = std::max(model_peak, model_bytes);
    }
    INFO("step " << step << " key " << key.first << "," << key.second);
    REQUIRE(loaded == !hit);
    REQUIRE(got->actions[0].item<int64_t>() == key.first * 100 + key.second);
    REQUIRE(cache.bytes() == model_bytes);
    REQUIRE(cache.entries() == static_cast<int64_t>(model.size()));
  }
  CHECK(cache.hits() == model_hits);
  CHECK(cache.misses() == 2000 - model_hits);
  CHECK(cache.peak_bytes() == model_peak);
  CHECK(model_hits > 100);  // the sequence did exercise hits and evictions
}

TEST_CASE("episode cache: a hit is the same object, bytes count observations too", "[episode_cache]") {
  EpisodeCache cache(1000);
  int loads = 0;
  auto load = [&] {
    ++loads;
    EpisodeSteps s = steps(4);
    s.obs["rgb"] = torch::zeros({4, 3, 2, 2}, torch::kUInt8);  // 48 bytes
    s.obs["pos"] = torch::zeros({4, 2}, torch::kFloat32);      // 32 bytes
    return s;
  };
  const auto a = cache.get({0, 5}, load), b = cache.get({0, 5}, load);
  CHECK(a.get() == b.get());
  CHECK(loads == 1);
  CHECK(a->bytes() == 32 + 48 + 32);
  CHECK(cache.bytes() == 112);
  // Keys differ by file as well as by episode.
  cache.get({1, 5}, load);
  CHECK(loads == 2);
  CHECK(cache.entries() == 2);
  cache.clear();
  CHECK(cache.entries() == 0);
  CHECK(cache.bytes() == 0);
  cache.get({0, 5}, load);
  CHECK(loads == 3);
  CHECK(cache.peak_bytes() == 224);  // the peak is a history, kept across clear()
}

TEST_CASE("episode cache: capacity 0 or less caches nothing", "[episode_cache]") {
  for (int64_t cap : {0, -1}) {
    EpisodeCache cache(cap);
    int loads = 0;
    for (int i = 0; i < 3; ++i) {
      const auto s = cache.get({0, 0}, [&] {
        ++loads;
        return steps(1, 7);
      });
      CHECK(s->actions[0].item<int64_t>() == 7);
    }
    CHECK(loads == 3);
    CHECK(cache.bytes() == 0);
    CHECK(cache.entries() == 0);
    CHECK(cache.hits() == 0);
  }
}

TEST_CASE("episode cache: an episode loaded meanwhile by another caller is the one kept", "[episode_cache]") {
  // load() runs outside the lock: here the outer load itself asks for the same key, as a second
  // thread would in the meantime. The inner copy is cached first; the outer call returns it.
  EpisodeCache cache(100);
  std::shared_ptr<const EpisodeSteps> inner;
  const auto outer = cache.get({0, 3}, [&] {
    inner = cache.get({0, 3}, [] { return steps(2, 2); });
    return steps(2, 1);
  });
  CHECK(outer.get() == inner.get());
  CHECK(outer->actions[0].item<int64_t>() == 2);
  CHECK(cache.bytes() == 16);
  CHECK(cache.entries() == 1);
  CHECK(cache.misses() == 2);

  // Real threads: whatever the interleaving, every caller gets the episode and the bound holds.
  EpisodeCache shared(8 * 20);
  std::vector<std::thread> threads;
  std::atomic<int> wrong{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 300; ++i) {
        const int64_t e = (i * 7 + t) % 9;
        const auto s = shared.get({0, e}, [e] { return steps(1 + e % 4, e); });
        if (s->actions[0].item<int64_t>() != e || s->length != 1 + e % 4) ++wrong;
        if (shared.bytes() > 8 * 20) ++wrong;
      }
    });
  for (auto& th : threads) th.join();
  CHECK(wrong == 0);
  CHECK(shared.peak_bytes() <= 8 * 20);
  CHECK(shared.hits() + shared.misses() == 1200);
}
