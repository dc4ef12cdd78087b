// The synthetic curricular source obeys the Batch contract and resumes exactly from its state.
#include <catch2/catch.hpp>

#include "cec/core/error.h"
#include "cec/train/synthetic_source.h"

using cec::train::SyntheticSource;
using cec::train::SyntheticSourceOptions;

namespace {
bool same(const cec::data::Batch& a, const cec::data::Batch& b) {
  if (a.sources != b.sources || a.obs.size() != b.obs.size()) return false;
  for (const auto& [k, v] : a.obs)
    if (!b.obs.count(k) || !torch::equal(v, b.obs.at(k))) return false;
  return torch::equal(a.actions, b.actions) && torch::equal(a.prev_actions, b.prev_actions) &&
         torch::equal(a.first, b.first) && torch::equal(a.mask, b.mask) && torch::equal(a.episode, b.episode);
}
}  // namespace

TEST_CASE("synthetic batches follow the Batch contract") {
  SyntheticSourceOptions o;
  o.batch_size = 3;
  o.chunk_len = 5;
  o.num_chunks = 4;
  o.image_key = "rgb";
  o.image_height = 6;
  o.image_width = 8;
  SyntheticSource src(o);
  const auto batch = src.next();
  REQUIRE(batch.batch_size() == 3);
  REQUIRE(batch.steps() == 20);
  REQUIRE(batch.num_chunks() == 4);
  REQUIRE(batch.sources.size() == 3);
  REQUIRE(batch.obs.at("state").sizes() == torch::IntArrayRef({3, 20, 4}));
  REQUIRE(batch.obs.at("rgb").sizes() == torch::IntArrayRef({3, 20, 3, 6, 8}));
  REQUIRE(batch.obs.at("rgb").scalar_type() == torch::kUInt8);
  auto mask = batch.mask.accessor<bool, 2>();
  auto ep = batch.episode.accessor<int64_t, 2>();
  auto act = batch.actions.accessor<int64_t, 2>();
  auto prev = batch.prev_actions.accessor<int64_t, 2>();
  auto first = batch.first.accessor<bool, 2>();
  for (int64_t b = 0; b < 3; ++b) {
    REQUIRE(first[b][0]);
    REQUIRE(prev[b][0] == -1);
    for (int64_t t = 1; t < 20; ++t) {
      REQUIRE_FALSE(first[b][t]);
      if (mask[b][t]) {
        REQUIRE(mask[b][t - 1]);  // real steps form a prefix
        REQUIRE(prev[b][t] == act[b][t - 1]);
        REQUIRE((ep[b][t] == ep[b][t - 1] || ep[b][t] == ep[b][t - 1] + 1));
      } else {
        REQUIRE(ep[b][t] == -1);
      }
      REQUIRE(act[b][t] >= 0);
      REQUIRE(act[b][t] < o.num_actions);
    }
  }
}

TEST_CASE("continuous synthetic actions stay in [-1, 1] with zero previous action at the start") {
  SyntheticSourceOptions o;
  o.action_dim = 3;
  SyntheticSource src(o);
  const auto batch = src.next();
  REQUIRE(batch.actions.sizes() == torch::IntArrayRef({2, 24, 3}));
  REQUIRE(batch.actions.abs().max().item<float>() <= 1.0f);
  REQUIRE(torch::equal(batch.prev_actions.select(1, 0), torch::zeros({2, 3})));
  REQUIRE(torch::equal(batch.prev_actions.slice(1, 1, 3), batch.actions.slice(1, 0, 2)));
}

TEST_CASE("a synthetic source restored from its state continues with the same batches") {
  SyntheticSourceOptions o;
  o.seed = 7;
  SyntheticSource a(o), b(o);
  a.next();
  const std::string saved = a.state();
  const auto expected1 = a.next();
  const auto expected2 = a.next();
  b.set_state(saved);
  REQUIRE(same(b.next(), expected1));
  REQUIRE(same(b.next(), expected2));
  SyntheticSource other_seed([&] {
    auto p = o;
    p.seed = 8;
    return p;
  }());
  REQUIRE_FALSE(same(other_seed.next(), SyntheticSource(o).next()));
  REQUIRE_THROWS_AS(b.set_state("garbage"), cec::Error);
}

TEST_CASE("impossible synthetic options fail naming the key") {
  SyntheticSourceOptions o;
  o.episodes_max = 0;
  REQUIRE_THROWS_WITH(SyntheticSource(o), Catch::Contains("synthetic.episodes_max"));
}
