// Categorical head: log_prob and entropy against hand-computed log-softmax, argmax, sampling
// frequencies from an explicit generator, and out-of-range actions rejected.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <cmath>

#include "cec/core/error.h"
#include "models/categorical_head.h"
#include "models/script_writer.h"
#include "script_parity.h"

using namespace cec::models;

TEST_CASE("categorical log_prob equals a hand-computed log-softmax gather") {
  torch::manual_seed(1);
  CategoricalHead head(10, CategoricalHeadOptions().n_actions(5).last_layer_gain(1.0));
  const auto p = head->forward(torch::randn({3, 4, 10}));
  REQUIRE(p.logits_na.sizes() == torch::IntArrayRef({3, 4, 5}));
  const auto actions = torch::randint(0, 5, {3, 4}, torch::kLong);
  const auto lp = head->log_prob(p, actions);
  const auto ent = head->entropy(p);
  const auto logits = p.logits_na.to(torch::kDouble);
  for (int64_t b = 0; b < 3; ++b)
    for (int64_t t = 0; t < 4; ++t) {
      double z = 0;
      for (int64_t k = 0; k < 5; ++k) z += std::exp(logits[b][t][k].item<double>());
      const int64_t a = actions[b][t].item<int64_t>();
      REQUIRE(lp[b][t].item<double>() == Approx(logits[b][t][a].item<double>() - std::log(z)).margin(1e-5));
      double h = 0;
      for (int64_t k = 0; k < 5; ++k) {
        const double pk = std::exp(logits[b][t][k].item<double>()) / z;
        h -= pk * std::log(pk);
      }
      REQUIRE(ent[b][t].item<double>() == Approx(h).margin(1e-5));
    }
}

TEST_CASE("categorical act: argmax and seeded sampling") {
  CategoricalHead head(4, CategoricalHeadOptions().n_actions(3));
  HeadParams p;
  const int64_t n = 30000;
  p.logits_na = torch::tensor({std::log(0.1f), std::log(0.2f), std::log(0.7f)}).view({1, 3}).expand({n, 3});
  REQUIRE((head->act(p, /*deterministic=*/true, nullptr) == 2).all().item<bool>());
  REQUIRE_THROWS(head->act(p, false, nullptr));
  cec::core::Rng rng(9);
  const auto a = head->act(p, false, &rng);
  REQUIRE(a.sizes() == torch::IntArrayRef({n}));
  const auto freq = torch::bincount(a, {}, 3).to(torch::kDouble) / static_cast<double>(n);
  REQUIRE(freq[0].item<double>() == Approx(0.1).margin(0.01));
  REQUIRE(freq[1].item<double>() == Approx(0.2).margin(0.01));
  REQUIRE(freq[2].item<double>() == Approx(0.7).margin(0.01));
  cec::core::Rng same(9);
  REQUIRE(torch::equal(head->act(p, false, &same), a));
}

TEST_CASE("categorical log_prob rejects out-of-range actions") {
  CategoricalHead head(4, CategoricalHeadOptions().n_actions(3));
  const auto p = head->forward(torch::randn({2, 4}));
  REQUIRE_THROWS_WITH(head->log_prob(p, torch::tensor({0, 3}, torch::kLong)), Catch::Contains("[0, 3)"));
  REQUIRE_THROWS_AS(head->log_prob(p, torch::tensor({0, -1}, torch::kLong)), cec::InputError);
  REQUIRE_THROWS_AS(head->log_prob(p, torch::zeros({2}, torch::kFloat)), cec::InputError);
}

TEST_CASE("categorical head: the TorchScript twins equal forward and the argmax action", "[export]") {
  for (int64_t layers : {1, 3}) {
    torch::manual_seed(7);
    CategoricalHead head(12, CategoricalHeadOptions().hidden(16).layers(layers).last_layer_gain(1.0));
    script::Writer W(*head, "head.");
    W.line(0, "def forward(self, h: Tensor) -> Dict[str, Tensor]:");
    categorical_head_script(W, head->options(), 1, "h", "head");
    W.line(1, "return params");
    W.line(0, "def action_of(self, params: Dict[str, Tensor]) -> Tensor:");
    categorical_action_script(W, 1);
    auto m = cec::models_test::compile_script(*head, "head.", W.str());
    for (int64_t n : {1, 4, 9}) {
      const auto h = torch::randn({n, 12});
      const auto native = head->forward(h);
      const auto params = m.forward({h});
      const auto logits = params.toGenericDict().at("logits").toTensor();
      cec::models_test::check_parity("categorical_head/logits", native.logits_na, logits);
      cec::models_test::check_parity("categorical_head/action", head->act(native, true, nullptr),
                                     m.run_method("action_of", params).toTensor());
    }
  }
}
