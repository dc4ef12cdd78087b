// Symbolic-view encoder: documented shapes for uint8 and float planes.
#include <catch2/catch.hpp>

#include "cec/core/error.h"
#include "models/symbolic_encoder.h"

using namespace cec::models;

TEST_CASE("symbolic encoder maps B x T x C x S x S to B x T x out_dim") {
  SymbolicEncoder enc(SymbolicEncoderOptions().in_shape({6, 9, 9}));
  const auto x = torch::randint(0, 2, {2, 4, 6, 9, 9}, torch::kUInt8);
  const auto y = enc->forward(x);
  REQUIRE(y.sizes() == torch::IntArrayRef({2, 4, 256}));
  REQUIRE(torch::allclose(enc->forward(x.to(torch::kFloat)), y));
  SymbolicEncoder small(SymbolicEncoderOptions().in_shape({3, 5, 5}).channels({4}).out_dim(16));
  REQUIRE(small->forward(torch::zeros({7, 3, 5, 5})).sizes() == torch::IntArrayRef({7, 16}));
  REQUIRE_THROWS_AS(small->forward(torch::zeros({7, 3, 5, 6})), cec::InputError);
}
