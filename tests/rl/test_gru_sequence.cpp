// The fused GRU unroll (cec/rl/gru_sequence.h) against torch::nn::GRUCell stepped through time
// under autograd, with the state zeroed at episode starts: every state and the gradients of a
// random loss in the inputs, the initial state and all four weights, in float and double.
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "cec/rl/gru_sequence.h"

using namespace cec::rl;

namespace {

struct Diff {
  double abs = 0, rel = 0;  // max |a - b| and that over max |b|
};

Diff diff(const torch::Tensor& a, const torch::Tensor& b) {
  const double d = (a - b).abs().max().item<double>();
  const double s = b.abs().max().item<double>();
  return {d, s > 0 ? d / s : d};
}

struct Case {
  torch::Tensor x, h0, first, upstream;
  torch::nn::GRUCell cell{nullptr};
};

Case make_case(torch::Dtype dtype, int64_t T, int64_t N, int64_t F, int64_t H) {
  torch::manual_seed(11);
  Case c;
  c.cell = torch::nn::GRUCell(F, H);
  c.cell->to(dtype);
  c.x = torch::randn({T, N, F}, dtype);
  c.h0 = torch::randn({N, H}, dtype);
  c.first = torch::rand({T, N}) < 0.15;
  c.first[0][0] = true;  // the carried-in state dropped at the first step
  c.first[T - 1][N - 1] = true;
  c.upstream = torch::randn({T, N, H}, dtype);
  return c;
}

// Values and gradients (x, h0, w_ih, w_hh, b_ih, b_hh) of sum(h_tnh * upstream).
std::vector<torch::Tensor> run(Case& c, bool fused) {
  auto x = c.x.clone().requires_grad_(true);
  auto h0 = c.h0.clone().requires_grad_(true);
  for (auto& p : c.cell->parameters()) p.mutable_grad() = torch::Tensor();
  torch::Tensor h_tnh;
  const auto keep = c.first.logical_not().to(x.scalar_type());
  if (fused) {
    h_tnh = gru_sequence(x, h0, keep, c.cell->weight_ih, c.cell->weight_hh, c.cell->bias_ih, c.cell->bias_hh);
  } else {
    std::vector<torch::Tensor> hs;
    auto h = h0;
    for (int64_t t = 0; t < x.size(0); ++t) {
      h = c.cell(x[t], h * keep[t].unsqueeze(1));
      hs.push_back(h);
    }
    h_tnh = torch::stack(hs);
  }
  (h_tnh * c.upstream).sum().backward();
  return {h_tnh.detach(), x.grad(), h0.grad(), c.cell->weight_ih.grad(), c.cell->weight_hh.grad(),
          c.cell->bias_ih.grad(), c.cell->bias_hh.grad()};
}

void compare(torch::Dtype dtype, double tol_rel) {
  const char* names[] = {"h", "dx", "dh0", "dw_ih", "dw_hh", "db_ih", "db_hh"};
  auto c = make_case(dtype, 16, 8, 32, 64);
  const auto ref = run(c, false);
  const auto got = run(c, true);
  Diff worst;
  for (size_t i = 0; i < ref.size(); ++i) {
    const Diff d = diff(got[i], ref[i]);
    std::printf("gru_sequence vs GRUCell (%s) %-6s max abs %.3g  rel %.3g\n",
                dtype == torch::kFloat64 ? "double" : "float", names[i], d.abs, d.rel);
    INFO(names[i] << ": max abs " << d.abs << ", rel " << d.rel);
    CHECK(d.rel < tol_rel);
    worst.abs = std::max(worst.abs, d.abs), worst.rel = std::max(worst.rel, d.rel);
  }
  std::printf("gru_sequence vs GRUCell (%s) all    max abs %.3g  rel %.3g\n",
              dtype == torch::kFloat64 ? "double" : "float", worst.abs, worst.rel);
}

}  // namespace

TEST_CASE("gru_sequence equals GRUCell stepped under autograd, values and gradients (float)", "[rl][gru]") {
  compare(torch::kFloat32, 1e-5);
}

TEST_CASE("gru_sequence equals GRUCell stepped under autograd, values and gradients (double)", "[rl][gru]") {
  compare(torch::kFloat64, 1e-12);
}

TEST_CASE("gru_sequence: an episode start cuts the gradient to earlier steps and to h0", "[rl][gru]") {
  auto c = make_case(torch::kFloat32, 5, 2, 3, 4);
  c.first.zero_();
  c.first[2][1] = true;
  c.upstream.zero_();
  c.upstream[4] = 1;
  const auto g = run(c, true);
  CHECK(g[1][0][1].abs().sum().item<double>() == 0);  // env 1, step 0: before its episode start
  CHECK(g[1][1][1].abs().sum().item<double>() == 0);
  CHECK(g[1][2][1].abs().sum().item<double>() > 0);
  CHECK(g[2][1].abs().sum().item<double>() == 0);      // h0 of env 1
  CHECK(g[1][0][0].abs().sum().item<double>() > 0);    // env 0 carries its state throughout
  CHECK(g[2][0].abs().sum().item<double>() > 0);
}

TEST_CASE("gru_sequence runs without autograd (acting) and gives the same states", "[rl][gru]") {
  auto c = make_case(torch::kFloat32, 4, 3, 5, 6);
  const auto keep = c.first.logical_not().to(torch::kFloat32);
  torch::Tensor a;
  {
    torch::NoGradGuard no_grad;
    a = gru_sequence(c.x, c.h0, keep, c.cell->weight_ih, c.cell->weight_hh, c.cell->bias_ih, c.cell->bias_hh);
  }
  const auto b = run(c, false)[0];
  CHECK(torch::allclose(a, b, 1e-5, 1e-6));
}

// Not a check: the time of both paths at the learner's minibatch shapes (bptt 16) of the
// quickstart's agents (8 chunks, features and state 64) and of `cec bench ppo` (16 chunks, 128),
// printed for docs/ppo.md.
TEST_CASE("gru_sequence vs GRUCell: forward + backward time per minibatch", "[rl][gru][timing]") {
  for (int64_t n : {8, 16}) {
    const int64_t width = n == 8 ? 64 : 128;
    auto c = make_case(torch::kFloat32, 16, n, width, width);
    for (bool fused : {false, true}) {
      for (int i = 0; i < 3; ++i) run(c, fused);  // warm-up
      const int reps = 50;
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < reps; ++i) run(c, fused);
      const double ms = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps * 1e3;
      std::printf("%s T=16 N=%lld F=H=%lld: %.3f ms forward + backward\n", fused ? "gru_sequence" : "GRUCell loop",
                  (long long)n, (long long)width, ms);
    }
  }
}
