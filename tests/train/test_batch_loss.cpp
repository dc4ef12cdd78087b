// The batch loss: chunked with carried memory it equals one unchunked pass and the NLL computed
// by hand; without cross-episodic attention nothing of an earlier episode reaches later steps.
#include <catch2/catch.hpp>

#include <cmath>

#include "cec/train/batch_loss.h"
#include "train_fixtures.h"

using cec::data::Batch;
using cec::models::CecPolicy;
using cec::train::batch_loss;
using train_test::tiny_policy;

namespace {
void copy_parameters(const torch::nn::Module& from, torch::nn::Module& to) {
  torch::NoGradGuard no_grad;
  auto dst = to.named_parameters();
  for (const auto& p : from.named_parameters()) dst[p.key()].copy_(p.value());
}

std::map<std::string, torch::Tensor> grads(const torch::nn::Module& m) {
  std::map<std::string, torch::Tensor> out;
  for (const auto& p : m.named_parameters())
    if (p.value().grad().defined()) out[p.key()] = p.value().grad().clone();
  return out;
}

// One sequence of episodes of the given lengths, padded to `steps`; random observations/actions.
Batch episodes_batch(const std::vector<int64_t>& lens, int64_t steps, int64_t chunk_len, uint64_t seed) {
  torch::manual_seed(seed);
  Batch b;
  b.chunk_len = chunk_len;
  b.obs["state"] = torch::randn({1, steps, 4});
  b.actions = torch::randint(0, 4, {1, steps}, torch::kInt64);
  b.episode = torch::full({1, steps}, -1, torch::kInt64);
  b.mask = torch::zeros({1, steps}, torch::kBool);
  int64_t t = 0;
  for (size_t e = 0; e < lens.size(); ++e)
    for (int64_t k = 0; k < lens[e]; ++k, ++t) {
      b.episode[0][t] = static_cast<int64_t>(e);
      b.mask[0][t] = true;
    }
  b.first = torch::zeros({1, steps}, torch::kBool);
  b.first[0][0] = true;
  b.prev_actions = torch::cat({torch::full({1, 1}, -1, torch::kInt64), b.actions.slice(1, 0, steps - 1)}, 1);
  b.sources = {"handmade"};
  return b;
}
}  // namespace

TEST_CASE("chunked loss with carried memory equals one pass over the whole sequence (loss and gradients)") {
  for (const bool continuous : {false, true}) {
    for (const int64_t max_len : {int64_t(8), int64_t(24)}) {
      INFO("continuous " << continuous << ", max_len " << max_len);
      torch::manual_seed(3);
      CecPolicy chunked(tiny_policy(8, max_len, continuous));
      CecPolicy whole(tiny_policy(24, max_len, continuous));
      copy_parameters(*chunked, *whole);

      auto src_opts = train_test::tiny_source(5);
      if (continuous) src_opts.action_dim = 2;
      cec::train::SyntheticSource src(src_opts);
      Batch batch = src.next();  // 3 chunks of 8
      REQUIRE(batch.num_chunks() == 3);
      Batch one_chunk = batch;
      one_chunk.chunk_len = 24;

      auto lc = batch_loss(*chunked, batch, true, torch::kCPU, nullptr);
      lc.loss.backward();
      auto lw = batch_loss(*whole, one_chunk, true, torch::kCPU, nullptr);
      lw.loss.backward();
      REQUIRE(lc.valid_steps == batch.mask.sum().item<int64_t>());
      REQUIRE(lc.loss.item<double>() == Approx(lw.loss.item<double>()).margin(1e-5));
      const auto gc = grads(*chunked), gw = grads(*whole);
      REQUIRE(gc.size() == gw.size());
      REQUIRE(gc.size() == chunked->named_parameters().size());
      for (const auto& [name, g] : gc) {
        INFO(name);
        REQUIRE(torch::allclose(g, gw.at(name), 1e-4, 1e-5));
      }

      // The NLL written out by hand from the unchunked pass's distribution parameters.
      torch::NoGradGuard no_grad;
      auto out = whole->forward(one_chunk.obs, one_chunk.prev_actions, one_chunk.first, whole->initial_state(2));
      double sum = 0;
      int64_t n = 0;
      for (int64_t b = 0; b < 2; ++b)
        for (int64_t t = 0; t < 24; ++t) {
          if (!batch.mask[b][t].item<bool>()) continue;
          ++n;
          if (!continuous) {
            const auto logits = out.params.logits_na[b][t].to(torch::kDouble);
            const int64_t a = batch.actions[b][t].item<int64_t>();
            double z = 0;
            for (int64_t i = 0; i < logits.size(0); ++i) z += std::exp(logits[i].item<double>());
            sum -= logits[a].item<double>() - std::log(z);
          } else {
            // Mixture of diagonal Gaussians: log sum_k w_k prod_d N(a_d | mu_kd, s_kd).
            const auto mu = out.params.means_nka[b][t].to(torch::kDouble);
            const auto s = out.params.scales_nka[b][t].to(torch::kDouble);
            const auto w = torch::softmax(out.params.mix_logits_nk[b][t].to(torch::kDouble), 0);
            const auto a = batch.actions[b][t].to(torch::kDouble);
            double p = 0;
            for (int64_t k = 0; k < mu.size(0); ++k) {
              double dens = w[k].item<double>();
              for (int64_t d = 0; d < mu.size(1); ++d) {
                const double sd = s[k][d].item<double>(), z = (a[d].item<double>() - mu[k][d].item<double>()) / sd;
                dens *= std::exp(-0.5 * z * z) / (sd * std::sqrt(2 * M_PI));
              }
              p += dens;
            }
            sum -= std::log(p);
          }
        }
      REQUIRE(n == lc.valid_steps);
      REQUIRE(lc.loss.item<double>() == Approx(sum / n).epsilon(1e-5));
    }
  }
}

TEST_CASE("isolate_episodes flags every episode start and resets its previous action") {
  Batch b = episodes_batch({3, 4, 2}, 12, 4, 1);
  const auto [first, prev] = cec::train::isolate_episodes(b);
  for (int64_t t = 0; t < 12; ++t) {
    INFO("step " << t);
    const bool start = t == 0 || t == 3 || t == 7;  // padding from t = 9 starts no episode
    REQUIRE(first[0][t].item<bool>() == start);
    REQUIRE(prev[0][t].item<int64_t>() == (start ? -1 : b.prev_actions[0][t].item<int64_t>()));
  }
  // Continuous actions are reset to zeros.
  b.actions = torch::rand({1, 12, 2});
  b.prev_actions = torch::rand({1, 12, 2}) + 1.0;
  const auto [first_c, prev_c] = cec::train::isolate_episodes(b);
  REQUIRE(torch::equal(prev_c[0][3], torch::zeros({2})));
  REQUIRE(torch::equal(prev_c[0][4], b.prev_actions[0][4]));
}

TEST_CASE("without cross-episodic attention, later episodes do not depend on earlier ones") {
  torch::manual_seed(11);
  CecPolicy policy(tiny_policy(8, 16));
  // Episode boundaries at steps 5 and 14 fall inside chunks; episode 1 spans two chunks.
  Batch a = episodes_batch({5, 9, 7}, 24, 8, 2);
  Batch b = a;
  // Change everything about episode 0 (observations and actions, hence the next previous action).
  torch::manual_seed(12);
  b.obs["state"] = a.obs.at("state").clone();
  b.obs["state"].slice(1, 0, 5).copy_(torch::randn({1, 5, 4}) * 3);
  b.actions = a.actions.clone();
  b.actions.slice(1, 0, 5).copy_((a.actions.slice(1, 0, 5) + 1).remainder(4));
  b.prev_actions = torch::cat({torch::full({1, 1}, -1, torch::kInt64), b.actions.slice(1, 0, 23)}, 1);
  // Score only episodes 1 and 2.
  for (Batch* x : {&a, &b}) {
    x->mask = x->mask.clone();
    x->mask.slice(1, 0, 5).fill_(false);
  }
  torch::NoGradGuard no_grad;
  const double isolated_a = batch_loss(*policy, a, false, torch::kCPU, nullptr).loss.item<double>();
  const double isolated_b = batch_loss(*policy, b, false, torch::kCPU, nullptr).loss.item<double>();
  REQUIRE(isolated_a == Approx(isolated_b).margin(1e-6));
  // With cross-episodic attention the same change does reach the later episodes.
  const double cross_a = batch_loss(*policy, a, true, torch::kCPU, nullptr).loss.item<double>();
  const double cross_b = batch_loss(*policy, b, true, torch::kCPU, nullptr).loss.item<double>();
  REQUIRE(std::abs(cross_a - cross_b) > 1e-4);
  // And the isolated loss equals scoring each later episode as a sequence of its own.
  Batch ep1 = episodes_batch({9}, 16, 8, 0), ep2 = episodes_batch({7}, 8, 8, 0);
  ep1.obs["state"].slice(1, 0, 9).copy_(a.obs.at("state").slice(1, 5, 14));
  ep1.actions.slice(1, 0, 9).copy_(a.actions.slice(1, 5, 14));
  ep1.prev_actions = torch::cat({torch::full({1, 1}, -1, torch::kInt64), ep1.actions.slice(1, 0, 15)}, 1);
  ep2.obs["state"].slice(1, 0, 7).copy_(a.obs.at("state").slice(1, 14, 21));
  ep2.actions.slice(1, 0, 7).copy_(a.actions.slice(1, 14, 21));
  ep2.prev_actions = torch::cat({torch::full({1, 1}, -1, torch::kInt64), ep2.actions.slice(1, 0, 7)}, 1);
  const double l1 = batch_loss(*policy, ep1, true, torch::kCPU, nullptr).loss.item<double>();
  const double l2 = batch_loss(*policy, ep2, true, torch::kCPU, nullptr).loss.item<double>();
  REQUIRE(isolated_a == Approx((9 * l1 + 7 * l2) / 16).margin(1e-5));
}

TEST_CASE("a malformed batch is refused naming its sources") {
  cec::train::SyntheticSource src(train_test::tiny_source());
  Batch batch = src.next();
  batch.chunk_len = 5;  // 24 steps are not whole chunks of 5
  CecPolicy policy(tiny_policy());
  REQUIRE_THROWS_WITH(batch_loss(*policy, batch, true, torch::kCPU, nullptr),
                      Catch::Contains("whole number of chunks") && Catch::Contains("synthetic seed 0 sequence 0"));
}

TEST_CASE("the NLL by episode index equals the loss of the batch scored on that episode alone") {
  torch::manual_seed(21);
  CecPolicy policy(tiny_policy(8, 16));
  const Batch a = episodes_batch({5, 9, 7}, 24, 8, 4);
  torch::NoGradGuard no_grad;
  for (const bool cross : {true, false}) {
    cec::train::EpisodeNll by;
    const auto all = batch_loss(*policy, a, cross, torch::kCPU, nullptr, &by);
    REQUIRE(by.nll.size() == 3);
    CHECK(by.steps == std::vector<double>{5, 9, 7});
    double total = 0;
    for (int64_t e = 0; e < 3; ++e) {
      // Second code path: the same batch with only episode e's steps scored.
      Batch only = a;
      only.mask = a.mask & a.episode.eq(e);
      const double le = batch_loss(*policy, only, cross, torch::kCPU, nullptr).loss.item<double>();
      CHECK(by.nll[static_cast<size_t>(e)] / by.steps[static_cast<size_t>(e)] == Approx(le).margin(1e-5));
      total += by.nll[static_cast<size_t>(e)];
    }
    CHECK(total / 21.0 == Approx(all.loss.item<double>()).margin(1e-5));
  }
}
