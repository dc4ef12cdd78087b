// Previous-action embedding: -1 ("no previous action") selects the extra last row.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include "cec/core/error.h"
#include "models/prev_action.h"
#include "models/script_writer.h"
#include "script_parity.h"

using namespace cec::models;

TEST_CASE("prev-action -1 uses the extra row and actions their own rows") {
  PrevActionEmbedding emb(PrevActionOptions(7).dim(16));
  const auto table = emb->table()->weight;
  REQUIRE(table.sizes() == torch::IntArrayRef({8, 16}));
  const auto prev = torch::tensor({-1, 0, 6, 3, -1, 2}, torch::kLong).view({2, 3});
  const auto e = emb->forward(prev);
  REQUIRE(e.sizes() == torch::IntArrayRef({2, 3, 16}));
  REQUIRE(torch::equal(e[0][0], table[7]));
  REQUIRE(torch::equal(e[1][1], table[7]));
  REQUIRE(torch::equal(e[0][1], table[0]));
  REQUIRE(torch::equal(e[0][2], table[6]));
  REQUIRE(torch::equal(e[1][0], table[3]));
  REQUIRE(!torch::equal(table[7], table[6]));
}

TEST_CASE("prev-action values outside -1 .. n-1 are input errors") {
  PrevActionEmbedding emb(PrevActionOptions(7));
  REQUIRE_THROWS_WITH(emb->forward(torch::tensor({7}, torch::kLong).view({1, 1})), Catch::Contains("[-1, 7)"));
  REQUIRE_THROWS_AS(emb->forward(torch::tensor({-2}, torch::kLong).view({1, 1})), cec::InputError);
  REQUIRE_THROWS_AS(emb->forward(torch::zeros({1, 1}, torch::kFloat)), cec::InputError);
}

TEST_CASE("prev-action embedding: the TorchScript twin equals forward", "[export]") {
  torch::manual_seed(6);
  PrevActionEmbedding emb(PrevActionOptions(7).dim(5));
  script::Writer W(*emb, "pa.");
  W.line(0, "def forward(self, prev: Tensor) -> Tensor:");
  const std::string rows = prev_action_script(W, emb->options(), 1, "prev", "pa");
  W.line(1, "return " + rows);
  auto m = cec::models_test::compile_script(*emb, "pa.", W.str());
  for (auto shape : {std::vector<int64_t>{1}, std::vector<int64_t>{3, 4}, std::vector<int64_t>{2, 9}}) {
    const auto prev = torch::randint(-1, 7, shape, torch::kInt64);
    cec::models_test::check_parity("prev_action", emb->forward(prev), m.forward({prev}).toTensor());
  }
}
