// Thread pool: every index runs exactly once, and exceptions reach the caller.
#include <catch2/catch.hpp>

#include <atomic>

#include "cec/core/thread_pool.h"

TEST_CASE("parallel_for runs each index exactly once, repeatedly") {
  cec::core::ThreadPool pool(3);
  for (int round = 0; round < 50; ++round) {
    std::vector<std::atomic<int>> hits(97);
    pool.parallel_for(97, [&](int64_t i) { hits[i]++; });
    for (auto& h : hits) REQUIRE(h.load() == 1);
  }
}

TEST_CASE("parallel_for rethrows a worker's exception") {
  cec::core::ThreadPool pool(2);
  REQUIRE_THROWS_WITH(pool.parallel_for(10, [](int64_t i) {
                        if (i == 7) throw std::runtime_error("item 7 failed");
                      }),
                      "item 7 failed");
}
