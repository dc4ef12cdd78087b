// The distributed layer inside one process: the job read from the environment (errors name the
// variable), the shards of a count, and two ranks on two threads over a real TCPStore + Gloo group
// on loopback: all-reduce, byte broadcast and gather, the divergence check naming the rank, and
// GradientSync's bucketed sums against the gradient of the summed loss computed directly.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <exception>
#include <map>
#include <thread>

#include "cec/core/error.h"
#include "cec/dist/dist_env.h"
#include "cec/dist/grad_sync.h"
#include "cec/dist/group.h"
#include "cec/dist/launch.h"

using namespace cec;

namespace {

std::optional<dist::DistEnv> env_of(const std::map<std::string, std::string>& vars) {
  return dist::env_from([&](const char* name) -> const char* {
    const auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  });
}

std::string error_of(const std::map<std::string, std::string>& vars) {
  try {
    env_of(vars);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Runs body(group) on two threads, as ranks 0 and 1 of one job; rethrows the first failure.
template <class F>
void two_ranks(F body) {
  const int port = dist::free_port();
  std::exception_ptr errors[2];
  std::thread threads[2];
  for (int r = 0; r < 2; ++r) {
    threads[r] = std::thread([&, r] {
      try {
        dist::DistEnv e;
        e.rank = r;
        e.world_size = 2;
        e.master_port = port;
        e.timeout_s = 60;
        auto group = std::make_shared<dist::Group>(e);
        body(group);
      } catch (...) {
        errors[r] = std::current_exception();
      }
    });
  }
  for (auto& t : threads) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace

TEST_CASE("dist env: unset WORLD_SIZE is a plain run, the variables are read and checked") {
  CHECK_FALSE(env_of({}).has_value());
  const auto e = env_of({{"WORLD_SIZE", "4"}, {"RANK", "3"}, {"LOCAL_RANK", "1"}, {"MASTER_ADDR", "node7"},
                         {"MASTER_PORT", "29611"}, {"CEC_DIST_TIMEOUT_S", "45"}});
  REQUIRE(e.has_value());
  CHECK(e->world_size == 4);
  CHECK(e->rank == 3);
  CHECK(e->local_rank == 1);
  CHECK(e->master_addr == "node7");
  CHECK(e->master_port == 29611);
  CHECK(e->timeout_s == 45);
  CHECK(env_of({{"WORLD_SIZE", "1"}, {"RANK", "0"}})->world_size == 1);  // no master needed alone

  CHECK_THAT(error_of({{"WORLD_SIZE", "2"}}), Catch::Contains("RANK"));
  CHECK_THAT(error_of({{"WORLD_SIZE", "2"}, {"RANK", "2"}, {"MASTER_ADDR", "a"}, {"MASTER_PORT", "1"}}),
             Catch::Contains("RANK") && Catch::Contains("[0, 1]") && Catch::Contains("'2'"));
  CHECK_THAT(error_of({{"WORLD_SIZE", "two"}, {"RANK", "0"}}), Catch::Contains("WORLD_SIZE") && Catch::Contains("'two'"));
  CHECK_THAT(error_of({{"WORLD_SIZE", "2"}, {"RANK", "0"}, {"MASTER_PORT", "29500"}}), Catch::Contains("MASTER_ADDR"));
  CHECK_THAT(error_of({{"WORLD_SIZE", "2"}, {"RANK", "0"}, {"MASTER_ADDR", "a"}, {"MASTER_PORT", "70000"}}),
             Catch::Contains("MASTER_PORT") && Catch::Contains("'70000'"));
}

TEST_CASE("shard_range: contiguous blocks that cover the count once, the first ones longer") {
  for (int64_t count : {0, 1, 5, 20, 21}) {
    for (int world : {1, 2, 3, 8}) {
      int64_t next = 0;
      for (int r = 0; r < world; ++r) {
        const auto [b, e] = dist::shard_range(count, r, world);
        CHECK(b == next);
        CHECK(e - b >= count / world);
        CHECK(e - b <= count / world + 1);
        next = e;
      }
      CHECK(next == count);
    }
  }
  CHECK(dist::shard_range(5, 0, 2) == std::pair<int64_t, int64_t>{0, 3});
  CHECK(dist::shard_range(5, 1, 2) == std::pair<int64_t, int64_t>{3, 5});
}

TEST_CASE("Group: all-reduce, broadcast and gather of bytes between two ranks on loopback") {
  two_ranks([](std::shared_ptr<dist::Group> g) {
    torch::Tensor t = torch::full({3}, static_cast<float>(g->rank() + 1));
    g->all_reduce_sum(t, "test");
    CHECK(torch::equal(t, torch::full({3}, 3.0f)));
    const std::string b = g->broadcast_bytes(g->rank() == 1 ? std::string("from one\0x", 10) : "", 1, "test");
    CHECK(b == std::string("from one\0x", 10));
    const auto all = g->all_gather_bytes(g->rank() == 0 ? "" : "rank one's longer text", "test");
    REQUIRE(all.size() == 2);
    CHECK(all[0].empty());
    CHECK(all[1] == "rank one's longer text");
    dist::check_same_on_all_ranks(*g, 42, "test values", "at the start");  // equal: no error
    try {
      dist::check_same_on_all_ranks(*g, g->rank() == 1 ? 7 : 42, "parameters", "after step 3");
      FAIL("a differing value must throw");
    } catch (const Error& e) {
      CHECK_THAT(e.what(), Catch::Contains("rank(s) 1 differ from rank 0's after step 3"));
    }
  });
}

TEST_CASE("GradientSync: buckets sum the ranks' gradients, also for a parameter one rank leaves unused") {
  // Parameters and inputs fixed by hand; rank r's loss uses inputs x[r]; rank 1 never uses w3.
  const auto w1_0 = torch::linspace(-1, 1, 12).view({4, 3});
  const auto w2_0 = torch::linspace(0.5, -0.5, 4);
  const auto w3_0 = torch::linspace(0, 1, 5);
  const std::vector<torch::Tensor> x = {torch::linspace(-2, 2, 6).view({2, 3}), torch::linspace(1, 3, 9).view({3, 3})};
  auto loss_of = [&](int r, const torch::Tensor& w1, const torch::Tensor& w2, const torch::Tensor& w3) {
    auto h = torch::tanh(torch::matmul(x[r], w1.t()));
    auto l = (torch::matmul(h, w2)).pow(2).sum();
    return r == 0 ? l + w3.pow(3).sum() : l;
  };
  // Reference: the gradient of loss_0 + loss_1 in one process.
  auto r1 = w1_0.clone().requires_grad_(), r2 = w2_0.clone().requires_grad_(), r3 = w3_0.clone().requires_grad_();
  (loss_of(0, r1, r2, r3) + loss_of(1, r1, r2, r3)).backward();

  for (int64_t bucket_bytes : {int64_t(1) << 20, int64_t(16)}) {  // one bucket; one per parameter
    INFO("bucket bytes " << bucket_bytes);
    two_ranks([&](std::shared_ptr<dist::Group> g) {
      auto w1 = w1_0.clone().requires_grad_(), w2 = w2_0.clone().requires_grad_(), w3 = w3_0.clone().requires_grad_();
      dist::GradientSync sync(g, {w1, w2, w3}, bucket_bytes);
      CHECK(sync.buckets() == (bucket_bytes == 16 ? 3 : 1));
      for (int step = 0; step < 2; ++step) {  // buffers are reused across steps
        w1.mutable_grad() = torch::Tensor();
        w2.mutable_grad() = torch::Tensor();
        w3.mutable_grad() = torch::Tensor();
        sync.prepare();
        loss_of(g->rank(), w1, w2, w3).backward();
        sync.finish();
        CHECK(torch::allclose(w1.grad(), r1.grad(), 1e-6, 1e-6));
        CHECK(torch::allclose(w2.grad(), r2.grad(), 1e-6, 1e-6));
        REQUIRE(w3.grad().defined());
        CHECK(torch::allclose(w3.grad(), r3.grad(), 1e-6, 1e-6));
      }
    });
  }
}
