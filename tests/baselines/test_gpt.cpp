// The GPT-2 of the return-conditioned baselines: a one-block reference written out by hand,
// incremental (KV-cached) decoding against one full forward, causality and key masking, HF's
// initialisation, dropout drawn from the given generator, and the n_positions limit.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "cec/baselines/algorithm.h"
#include "cec/baselines/rc/gpt.h"
#include "cec/core/error.h"

using namespace cec::baselines::rc;

namespace {
GptOptions tiny_gpt(int64_t layers = 2) {
  GptOptions o;
  o.width = 16;
  o.layers = layers;
  o.heads = 4;
  o.n_positions = 64;
  return o;
}

torch::Tensor param(Gpt& g, const std::string& name) { return g->named_parameters()[name]; }

torch::Tensor layer_norm(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b) {
  const auto mu = x.mean(-1, true);
  const auto var = (x - mu).pow(2).mean(-1, true);
  return (x - mu) / torch::sqrt(var + 1e-5) * w + b;
}
}  // namespace

TEST_CASE("gpt: one block equals a reference written out per query and head", "[rc][gpt]") {
  torch::manual_seed(3);
  Gpt g(tiny_gpt(1));
  g->eval();
  torch::NoGradGuard no_grad;
  const int64_t L = 5, W = 16, H = 4, D = 4;
  const auto x = torch::randn({1, L, W});
  auto mask = torch::ones({1, L}, torch::kBool);
  mask[0][1] = false;  // a padded key in the middle: no later token may attend to it
  const auto y = g->forward(x, mask).hidden_blw;

  const auto h0 = x[0] + param(g, "wpe0");
  const auto a_in = layer_norm(h0, param(g, "block0_ln1.weight"), param(g, "block0_ln1.bias"));
  const auto qkv = torch::matmul(a_in, param(g, "block0_qkv.weight").t()) + param(g, "block0_qkv.bias");
  auto attn = torch::zeros({L, W});
  for (int64_t i = 0; i < L; ++i)
    for (int64_t h = 0; h < H; ++h) {
      const auto q = qkv[i].slice(0, h * D, (h + 1) * D);
      std::vector<double> s;
      std::vector<int64_t> keys;
      for (int64_t j = 0; j <= i; ++j) {
        if (!mask[0][j].item<bool>()) continue;
        const auto k = qkv[j].slice(0, W + h * D, W + (h + 1) * D);
        s.push_back((q * k).sum().item<double>() / std::sqrt(static_cast<double>(D)));
        keys.push_back(j);
      }
      const double mx = *std::max_element(s.begin(), s.end());
      double z = 0;
      for (auto v : s) z += std::exp(v - mx);
      for (size_t n = 0; n < keys.size(); ++n) {
        const auto v = qkv[keys[n]].slice(0, 2 * W + h * D, 2 * W + (h + 1) * D);
        attn[i].slice(0, h * D, (h + 1) * D) += v * (std::exp(s[n] - mx) / z);
      }
    }
  const auto h1 = h0 + torch::matmul(attn, param(g, "block0_attn_proj.weight").t()) + param(g, "block0_attn_proj.bias");
  const auto m_in = layer_norm(h1, param(g, "block0_ln2.weight"), param(g, "block0_ln2.bias"));
  const auto fc = torch::relu(torch::matmul(m_in, param(g, "block0_fc1.weight").t()) + param(g, "block0_fc1.bias"));
  const auto h2 = h1 + torch::matmul(fc, param(g, "block0_fc2.weight").t()) + param(g, "block0_fc2.bias");
  const auto ref = layer_norm(h2, param(g, "ln_f.weight"), param(g, "ln_f.bias"));
  REQUIRE(torch::allclose(y[0], ref, 1e-5, 1e-5));
}

TEST_CASE("gpt: feeding tokens a few at a time with the KV cache equals one full forward", "[rc][gpt]") {
  torch::manual_seed(5);
  Gpt g(tiny_gpt(3));
  g->eval();
  torch::NoGradGuard no_grad;
  const int64_t B = 2, L = 11;
  const auto x = torch::randn({B, L, 16});
  auto mask = torch::ones({B, L}, torch::kBool);
  mask[0].slice(0, 0, 2).fill_(false);  // left padding (AT's stored context)
  mask[1].slice(0, 8).fill_(false);     // right padding (training batches)
  const auto full = g->forward(x, mask).hidden_blw;

  GptCache cache;
  std::vector<torch::Tensor> parts;
  int64_t at = 0;
  for (int64_t n : {2, 3, 1, 5}) {
    auto out = g->forward(x.slice(1, at, at + n), mask.slice(1, at, at + n), cache);
    parts.push_back(out.hidden_blw);
    cache = out.cache;
    at += n;
  }
  REQUIRE(cache.length() == L);
  REQUIRE((torch::cat(parts, 1) - full).abs().max().item<double>() < 1e-5);

  // Cache bookkeeping: drop_front keeps the newest tokens, concat skips empty parts.
  const auto tail = cache.drop_front(4);
  REQUIRE(tail.length() == L - 4);
  REQUIRE(torch::equal(tail.keys_bhpk[2], cache.keys_bhpk[2].slice(2, 4)));
  REQUIRE(torch::equal(tail.values_bhpk[0], cache.values_bhpk[0].slice(2, 4)));
  const auto joined = GptCache::concat({GptCache{}, cache.drop_front(L - 2), tail});
  REQUIRE(joined.length() == 2 + L - 4);
  REQUIRE(torch::equal(joined.keys_bhpk[1].slice(2, 2), tail.keys_bhpk[1]));
}

TEST_CASE("gpt: causal, and padded keys change nothing", "[rc][gpt]") {
  torch::manual_seed(6);
  Gpt g(tiny_gpt());
  g->eval();
  torch::NoGradGuard no_grad;
  const auto x = torch::randn({1, 8, 16});
  auto mask = torch::ones({1, 8}, torch::kBool);
  mask[0][2] = false;
  const auto y = g->forward(x, mask).hidden_blw;
  auto x2 = x.clone();
  x2[0][5] += torch::randn({16});  // a later token
  const auto y2 = g->forward(x2, mask).hidden_blw;
  REQUIRE(torch::allclose(y.slice(1, 0, 5), y2.slice(1, 0, 5), 1e-6, 1e-6));
  REQUIRE_FALSE(torch::allclose(y[0][5], y2[0][5], 1e-3, 1e-3));
  auto x3 = x.clone();
  x3[0][2] += torch::randn({16});  // the padded token
  const auto y3 = g->forward(x3, mask).hidden_blw;
  for (int64_t i : {0, 1, 3, 4, 5, 6, 7}) REQUIRE(torch::allclose(y[0][i], y3[0][i], 1e-6, 1e-6));
}

TEST_CASE("gpt: HF GPT-2 initialisation", "[rc][gpt]") {
  torch::manual_seed(7);
  GptOptions o;
  o.width = 64;
  o.layers = 2;
  o.heads = 4;
  Gpt g(o);
  const double proj = 0.02 / std::sqrt(2.0 * 2.0);
  for (const auto& p : g->named_parameters()) {
    const auto& name = p.key();
    const auto& v = p.value();
    INFO(name);
    if (name.find("ln") != std::string::npos) {
      const double want = name.find("weight") != std::string::npos ? 1.0 : 0.0;
      REQUIRE((v == want).all().item<bool>());
    } else if (name.find("bias") != std::string::npos) {
      REQUIRE((v == 0).all().item<bool>());
    } else if (name == "wpe0") {
      REQUIRE(v.numel() == 64);
      REQUIRE(v.std().item<double>() == Approx(0.02).epsilon(0.3));
    } else {
      const bool scaled = name.find("attn_proj") != std::string::npos || name.find("fc2") != std::string::npos;
      REQUIRE(v.mean().item<double>() == Approx(0.0).margin(0.002));
      REQUIRE(v.std().item<double>() == Approx(scaled ? proj : 0.02).epsilon(0.05));
    }
  }
}

TEST_CASE("gpt: dropout masks come from the given generator, n_positions bounds cache + new", "[rc][gpt]") {
  torch::manual_seed(8);
  auto o = tiny_gpt();
  o.n_positions = 6;
  Gpt g(o);
  torch::NoGradGuard no_grad;
  g->train();
  const auto x = torch::randn({1, 4, 16});
  const auto m = torch::ones({1, 4}, torch::kBool);
  cec::core::Rng r1(4), r2(4);
  auto g1 = cec::baselines::torch_generator(r1), g2 = cec::baselines::torch_generator(r2);
  const auto a = g->forward(x, m, {}, &g1).hidden_blw;
  const auto b = g->forward(x, m, {}, &g2).hidden_blw;
  REQUIRE(torch::equal(a, b));
  REQUIRE_THROWS_AS(g->forward(x, m), cec::Error);  // training with dropout needs a generator
  g->eval();
  REQUIRE_FALSE(torch::allclose(a, g->forward(x, m).hidden_blw, 1e-4, 1e-4));
  const auto cache = g->forward(x, m).cache;
  REQUIRE_NOTHROW(g->forward(x.slice(1, 0, 2), m.slice(1, 0, 2), cache));
  REQUIRE_THROWS_WITH(g->forward(x.slice(1, 0, 3), m.slice(1, 0, 3), cache), Catch::Contains("n_positions"));
}
