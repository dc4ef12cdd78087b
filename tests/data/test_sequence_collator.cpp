// Tests of concatenation and collation on hand-built episodes: chunk padding, loss mask, first
// flags, previous actions across episode and chunk boundaries, episode indices, max_chunks.
#include <catch2/catch.hpp>

#include "cec/core/error.h"
#include "cec/data/sequence_collator.h"

using namespace cec::data;

namespace {

// Episode `tag` of T steps: obs "x" float32 [T,1] = tag * 100 + t; actions tag * 10 + t (discrete)
// or [T,2] = (tag, t) (continuous).
std::shared_ptr<const EpisodeSteps> ep(int64_t tag, int64_t T, bool discrete = true) {
  auto e = std::make_shared<EpisodeSteps>();
  e->length = T;
  e->obs["x"] = (torch::arange(T, torch::kFloat32) + 100.0f * tag).unsqueeze(1);
  if (discrete)
    e->actions = torch::arange(T, torch::kInt64) + 10 * tag;
  else
    e->actions = torch::stack({torch::full({T}, float(tag)), torch::arange(T, torch::kFloat32)}, 1);
  return e;
}

template <class T>
std::vector<T> row(const torch::Tensor& t) {
  auto c = t.contiguous();
  return std::vector<T>(c.data_ptr<T>(), c.data_ptr<T>() + c.numel());
}

}  // namespace

TEST_CASE("two sequences of different lengths collate into whole chunks") {
  // Sequence 0: episodes of 3 and 4 steps (T = 7); sequence 1: one episode of 2 steps.
  std::vector<SequenceSteps> seqs{{{ep(1, 3), ep(2, 4)}, "s0"}, {{ep(5, 2)}, "s1"}};
  const Batch b = collate_sequences(seqs, 3);
  REQUIRE(b.chunk_len == 3);
  REQUIRE(b.batch_size() == 2);
  REQUIRE(b.steps() == 9);  // ceil(7 / 3) = 3 chunks
  REQUIRE(b.num_chunks() == 3);
  CHECK(b.sources == std::vector<std::string>{"s0", "s1"});

  CHECK(row<bool>(b.mask[0]) == std::vector<bool>{1, 1, 1, 1, 1, 1, 1, 0, 0});
  CHECK(row<bool>(b.mask[1]) == std::vector<bool>{1, 1, 0, 0, 0, 0, 0, 0, 0});
  // first only at step 0 of a sequence: not at the episode boundary (t = 3) nor at chunk starts.
  CHECK(row<bool>(b.first[0]) == std::vector<bool>{1, 0, 0, 0, 0, 0, 0, 0, 0});
  CHECK(row<bool>(b.first[1]) == std::vector<bool>{1, 0, 0, 0, 0, 0, 0, 0, 0});
  CHECK(row<int64_t>(b.episode[0]) == std::vector<int64_t>{0, 0, 0, 1, 1, 1, 1, -1, -1});
  CHECK(row<int64_t>(b.episode[1]) == std::vector<int64_t>{0, 0, -1, -1, -1, -1, -1, -1, -1});
  CHECK(row<int64_t>(b.actions[0]) == std::vector<int64_t>{10, 11, 12, 20, 21, 22, 23, 0, 0});
  // Previous actions: -1 only at the start; across the episode boundary (t = 3, also a chunk
  // start) and the chunk boundary at t = 6 the previous step's action is carried.
  CHECK(row<int64_t>(b.prev_actions[0]) == std::vector<int64_t>{-1, 10, 11, 12, 20, 21, 22, 0, 0});
  CHECK(row<int64_t>(b.prev_actions[1]) == std::vector<int64_t>{-1, 50, 0, 0, 0, 0, 0, 0, 0});
  CHECK(row<float>(b.obs.at("x")[0].squeeze(1)) == std::vector<float>{100, 101, 102, 200, 201, 202, 203, 0, 0});
  CHECK(row<float>(b.obs.at("x")[1].squeeze(1)) == std::vector<float>{500, 501, 0, 0, 0, 0, 0, 0, 0});
  CHECK(b.obs.at("x").sizes() == torch::IntArrayRef({2, 9, 1}));
}

TEST_CASE("continuous actions start from zeros and carry across boundaries") {
  std::vector<SequenceSteps> seqs{{{ep(1, 2, false), ep(2, 2, false)}, "s"}};
  const Batch b = collate_sequences(seqs, 4);
  REQUIRE(b.actions.sizes() == torch::IntArrayRef({1, 4, 2}));
  const auto prev = b.prev_actions[0];
  CHECK(row<float>(prev[0]) == std::vector<float>{0, 0});
  CHECK(row<float>(prev[1]) == std::vector<float>{1, 0});
  CHECK(row<float>(prev[2]) == std::vector<float>{1, 1});  // last action of episode 0
  CHECK(row<float>(prev[3]) == std::vector<float>{2, 0});
  CHECK(b.actions.scalar_type() == torch::kFloat32);
}

TEST_CASE("a sequence that fills its last chunk exactly has no padding") {
  std::vector<SequenceSteps> seqs{{{ep(0, 2), ep(1, 2)}, "s"}};
  const Batch b = collate_sequences(seqs, 2);
  CHECK(b.steps() == 4);
  CHECK(b.mask.all().item<bool>());
  CHECK(row<int64_t>(b.episode[0]) == std::vector<int64_t>{0, 0, 1, 1});
}

TEST_CASE("max_chunks cuts long sequences after whole chunks") {
  std::vector<SequenceSteps> seqs{{{ep(1, 5), ep(2, 5)}, "long"}, {{ep(3, 2)}, "short"}};
  const Batch b = collate_sequences(seqs, 3, 2);
  REQUIRE(b.steps() == 6);
  CHECK(row<bool>(b.mask[0]) == std::vector<bool>{1, 1, 1, 1, 1, 1});
  CHECK(row<int64_t>(b.episode[0]) == std::vector<int64_t>{0, 0, 0, 0, 0, 1});
  CHECK(row<int64_t>(b.prev_actions[0]) == std::vector<int64_t>{-1, 10, 11, 12, 13, 14});
  CHECK(row<bool>(b.mask[1]) == std::vector<bool>{1, 1, 0, 0, 0, 0});
}

TEST_CASE("episodes with different observation types cannot share a batch") {
  auto odd = std::make_shared<EpisodeSteps>(*ep(2, 2));
  odd->obs["x"] = torch::zeros({2, 3});
  std::vector<SequenceSteps> seqs{{{ep(1, 2), odd}, "curriculum 'c' batch 0 sequence 0"}};
  CHECK_THROWS_WITH(collate_sequences(seqs, 4), Catch::Contains("batch 0 sequence 0") && Catch::Contains("obs/x") &&
                                                    Catch::Contains("float32 [1]") && Catch::Contains("float32 [3]"));
}
