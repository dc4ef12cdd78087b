// The public CEC release's Transformer-XL block and initialisation, pinned from first principles:
// a scalar re-implementation of the block on a tiny net is compared with every
// code path of the module, variants without each release point are shown to differ, and the
// initial row norms, zero biases and the initial attention-logit scale are checked against the
// release's measured values.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "models/cec_policy.h"
#include "models/transformer_xl.h"

using cec::models::TransformerXL;
using cec::models::TransformerXLOptions;

namespace {

using Vec = std::vector<double>;
using Mat = std::vector<Vec>;  // [rows][cols]

// Which release points the scalar block applies (all true = the release).
struct Variant {
  bool ln_pre_every_block = true;  // false: one LayerNorm before block 0 only
  bool relu_after_w2 = true;
};

struct Params {
  std::map<std::string, torch::Tensor> t;
  Mat mat(const std::string& name) const {
    const torch::Tensor w = t.at(name).to(torch::kDouble).contiguous();
    Mat m(w.size(0), Vec(w.size(1)));
    for (int64_t i = 0; i < w.size(0); ++i)
      for (int64_t j = 0; j < w.size(1); ++j) m[i][j] = w[i][j].item<double>();
    return m;
  }
  Vec vec(const std::string& name) const {
    const torch::Tensor w = t.at(name).to(torch::kDouble).contiguous();
    Vec v(w.size(0));
    for (int64_t i = 0; i < w.size(0); ++i) v[i] = w[i].item<double>();
    return v;
  }
  bool has(const std::string& name) const { return t.count(name) > 0; }
};

Vec affine(const Mat& w, const Vec& x, const Vec* bias) {
  Vec y(w.size(), 0.0);
  for (size_t o = 0; o < w.size(); ++o) {
    for (size_t i = 0; i < x.size(); ++i) y[o] += w[o][i] * x[i];
    if (bias) y[o] += (*bias)[o];
  }
  return y;
}

Vec layer_norm(const Vec& x, const Vec& g, const Vec& b) {
  double mean = 0, var = 0;
  for (double v : x) mean += v;
  mean /= x.size();
  for (double v : x) var += (v - mean) * (v - mean);
  var /= x.size();
  Vec y(x.size());
  for (size_t i = 0; i < x.size(); ++i) y[i] = (x[i] - mean) / std::sqrt(var + 1e-5) * g[i] + b[i];
  return y;
}

Vec relu(Vec x) {
  for (auto& v : x) v = std::max(0.0, v);
  return x;
}

// One sequence of L steps from an empty memory (no reset after step 0), written from the
// release's description with loops only.
Mat scalar_txl(const Params& P, const TransformerXLOptions& o, Mat x, const Variant& var) {
  const int64_t L = static_cast<int64_t>(x.size()), D = o.hidden(), H = o.heads(), dh = D / H;
  const int64_t n = o.n_rel_basis(), M = o.max_len();
  if (!var.ln_pre_every_block)
    for (auto& row : x) row = layer_norm(row, P.vec("block0_ln_pre.weight"), P.vec("block0_ln_pre.bias"));
  for (int64_t l = 0; l < o.layers(); ++l) {
    const std::string p = "block" + std::to_string(l) + "_";
    if (var.ln_pre_every_block)
      for (auto& row : x) row = layer_norm(row, P.vec(p + "ln_pre.weight"), P.vec(p + "ln_pre.bias"));
    const Vec bq = P.vec(p + "q.bias"), br = P.vec(p + "rel.bias");
    Mat q(L), k(L), v(L), r(L);
    for (int64_t t = 0; t < L; ++t) {
      const Vec h = layer_norm(x[t], P.vec(p + "ln_attn.weight"), P.vec(p + "ln_attn.bias"));
      q[t] = affine(P.mat(p + "q.weight"), h, &bq);
      k[t] = affine(P.mat(p + "k.weight"), h, nullptr);
      v[t] = affine(P.mat(p + "v.weight"), h, nullptr);
      r[t] = affine(P.mat(p + "rel.weight"), h, &br);
    }
    const Mat basis = P.mat(p + "rel_basis");
    const Vec bp = P.vec(p + "proj.bias"), b2 = P.vec(p + "w2.bias");
    Mat out = x;
    for (int64_t i = 0; i < L; ++i) {
      Vec a(D, 0.0);
      for (int64_t hd = 0; hd < H; ++hd) {
        const int64_t j0 = std::max<int64_t>(0, i - M + 1);
        Vec logit;
        for (int64_t j = j0; j <= i; ++j) {
          double s = 0;
          for (int64_t c = hd * dh; c < (hd + 1) * dh; ++c) s += q[i][c] * k[j][c];
          s /= static_cast<double>(dh);
          for (int64_t b = 0; b < n; ++b) s += r[i][hd * n + b] * basis[b][i - j];
          logit.push_back(s);
        }
        double mx = -1e300, z = 0;
        for (double s : logit) mx = std::max(mx, s);
        for (double& s : logit) z += (s = std::exp(s - mx));
        for (int64_t j = j0; j <= i; ++j)
          for (int64_t c = hd * dh; c < (hd + 1) * dh; ++c) a[c] += logit[j - j0] / z * v[j][c];
      }
      const Vec pr = affine(P.mat(p + "proj.weight"), a, &bp);
      for (int64_t c = 0; c < D; ++c) out[i][c] += pr[c];
      const Vec mid = relu(affine(P.mat(p + "w1.weight"), layer_norm(out[i], P.vec(p + "ln_mlp.weight"),
                                                                     P.vec(p + "ln_mlp.bias")), nullptr));
      Vec branch = affine(P.mat(p + "w2.weight"), mid, &b2);
      if (var.relu_after_w2) branch = relu(branch);
      for (int64_t c = 0; c < D; ++c) out[i][c] += branch[c];
    }
    x = out;
  }
  return x;
}

torch::Tensor to_tensor(const Mat& m) {
  torch::Tensor t = torch::empty({1, static_cast<int64_t>(m.size()), static_cast<int64_t>(m[0].size())}, torch::kDouble);
  for (size_t i = 0; i < m.size(); ++i)
    for (size_t j = 0; j < m[i].size(); ++j) t[0][i][j] = m[i][j];
  return t;
}

TransformerXLOptions tiny() {
  return TransformerXLOptions().hidden(4).layers(2).heads(2).pointwise_ratio(2).context_len(3).memory_size(6).n_rel_basis(2);
}

// Every parameter redrawn at O(1) (biases and LayerNorm affines included), so that no release point
// can hide behind a zero bias or a unit gain.
Params randomise(TransformerXL& m, uint64_t seed) {
  torch::manual_seed(seed);
  Params P;
  torch::NoGradGuard no_grad;
  for (auto& kv : m->named_parameters()) {
    kv.value().copy_(torch::randn_like(kv.value()) * 0.7);
    P.t[kv.key()] = kv.value().detach().clone();
  }
  return P;
}

double max_rel(const torch::Tensor& a, const torch::Tensor& b) {
  return ((a - b).abs().max() / b.abs().max()).item<double>();
}

double row_norm_mean(const torch::Tensor& w) { return w.norm(2, {1}).mean().item<double>(); }
double row_norm_spread(const torch::Tensor& w) {
  const auto r = w.norm(2, {1});
  return (r.max() - r.min()).item<double>();
}

}  // namespace

TEST_CASE("the block equals a hand-written release block on a tiny net, on every code path", "[txl][release]") {
  const auto o = tiny();
  TransformerXL m(o);
  m->to(torch::kDouble);
  const Params P = randomise(m, 7);
  const int64_t L = 7;  // longer than max_len 3, so the band cuts old keys
  torch::manual_seed(8);
  const torch::Tensor x = torch::randn({1, L, o.hidden()}, torch::kDouble) * 3.0 + 1.0;
  Mat xs(L, Vec(o.hidden()));
  for (int64_t t = 0; t < L; ++t)
    for (int64_t c = 0; c < o.hidden(); ++c) xs[t][c] = x[0][t][c].item<double>();
  const torch::Tensor want = to_tensor(scalar_txl(P, o, xs, Variant{}));
  torch::Tensor first = torch::zeros({1, L}, torch::kBool);
  first[0][0] = true;

  CHECK(max_rel(m->forward_reference(x, first), want) < 1e-12);
  auto state = m->initial_state(1);
  std::vector<torch::Tensor> ys;
  for (int64_t t = 0; t < L; t += 3) {
    const int64_t len = std::min<int64_t>(3, L - t);
    auto [y, next] = m->forward(x.narrow(1, t, len), first.narrow(1, t, len), state);
    ys.push_back(y);
    state = next;
  }
  CHECK(max_rel(torch::cat(ys, 1), want) < 1e-12);

  // The one-step path (float model, fp32 or fp16 weights) step by step.
  m->to(torch::kFloat);
  auto s1 = m->initial_state(1);
  std::vector<torch::Tensor> steps;
  for (int64_t t = 0; t < L; ++t) steps.push_back(m->step(x[0][t].unsqueeze(0).to(torch::kFloat), first[0][t].unsqueeze(0), s1));
  CHECK(max_rel(torch::stack(steps, 1).to(torch::kDouble), want) < 3e-3);

  // Each release point is visible: without it the output is measurably different.
  Variant once;
  once.ln_pre_every_block = false;
  Variant no_relu;
  no_relu.relu_after_w2 = false;
  CHECK(max_rel(to_tensor(scalar_txl(P, o, xs, once)), want) > 0.05);
  CHECK(max_rel(to_tensor(scalar_txl(P, o, xs, no_relu)), want) > 0.05);
}

TEST_CASE("every block starts by replacing the stream with its own LayerNorm", "[txl][release]") {
  // A consequence of x = LN_pre(x) at the top of block 0: the output does not depend on the input's
  // per-step offset and (positive) scale, up to LayerNorm's eps.
  const auto o = tiny();
  TransformerXL m(o);
  m->to(torch::kDouble);
  randomise(m, 3);
  torch::manual_seed(4);
  const torch::Tensor x = torch::randn({2, 5, o.hidden()}, torch::kDouble) * 3.0;
  const torch::Tensor first = torch::zeros({2, 5}, torch::kBool).index_fill_(1, torch::tensor({0}), true);
  const torch::Tensor y = m->forward_reference(x, first);
  const torch::Tensor scale = torch::rand({2, 5, 1}, torch::kDouble) * 50 + 10, shift = torch::randn({2, 5, 1}, torch::kDouble) * 100;
  CHECK(max_rel(m->forward_reference(x * scale + shift, first), y) < 1e-4);
  // Each block has its own LayerNorm (parameters block<l>_ln_pre), none outside the blocks.
  std::vector<std::string> names;
  for (const auto& kv : m->named_parameters()) names.push_back(kv.key());
  for (int64_t l = 0; l < o.layers(); ++l) {
    const std::string p = "block" + std::to_string(l) + "_";
    CHECK(std::count(names.begin(), names.end(), p + "ln_pre.weight") == 1);
    CHECK(std::count(names.begin(), names.end(), p + "w1.bias") == 0);  // W1 has no bias
    CHECK(std::count(names.begin(), names.end(), p + "w2.bias") == 1);
  }
  CHECK(std::count(names.begin(), names.end(), "ln_pre.weight") == 0);
}

TEST_CASE("initialisation: the release's row norms and zero biases", "[txl][release]") {
  // Maze preset (4 blocks): the mean row norms measured on the release's 4-block net.
  TransformerXL m(TransformerXLOptions{});
  const std::map<std::string, double> want = {{"q", 0.100}, {"k", 0.200}, {"v", 0.595}, {"proj", 0.595},
                                              {"rel", 0.100}, {"w1", 1.000}, {"w2", 0.354}};
  auto params = m->named_parameters();
  for (int64_t l = 0; l < 4; ++l) {
    for (const auto& [layer, norm] : want) {
      const std::string name = "block" + std::to_string(l) + "_" + layer;
      INFO(name);
      const torch::Tensor w = params[name + ".weight"];
      CHECK(std::abs(row_norm_mean(w) - norm) < 1e-3);
      CHECK(row_norm_spread(w) < 1e-5);  // every row, not only on average
      if (params.contains(name + ".bias")) CHECK(params[name + ".bias"].abs().max().item<double>() == 0.0);
    }
  }
  // Two blocks (manipulation preset): init scale 2^-0.5, so W2 = 2^-0.5 * 2^-0.5 = 0.5 and
  // v = proj = sqrt(0.5).
  TransformerXL m2(TransformerXLOptions().hidden(400).layers(2).context_len(200).memory_size(400));
  auto p2 = m2->named_parameters();
  CHECK(std::abs(row_norm_mean(p2["block1_w2.weight"]) - 0.5) < 1e-4);
  CHECK(std::abs(row_norm_mean(p2["block1_v.weight"]) - std::sqrt(0.5)) < 1e-4);
  CHECK(std::abs(row_norm_mean(p2["block1_q.weight"]) - 0.1) < 1e-4);
}

TEST_CASE("initial attention logits have the release's scale on unit input", "[txl][release]") {
  // q rows of norm 0.1 and k rows of norm 0.2 on unit-variance input: q_c ~ N(0, 0.01), k_c ~
  // N(0, 0.04), so a logit sum_c q_c k_c / d_head over d_head = 32 has std
  // sqrt(32 * 0.01 * 0.04) / 32 = 0.0035 (LibTorch's default init gives 0.059).
  torch::manual_seed(11);
  TransformerXL m(TransformerXLOptions{});
  auto params = m->named_parameters();
  const torch::Tensor h = torch::randn({4096, 256});
  const torch::Tensor q = torch::linear(h, params["block0_q.weight"], params["block0_q.bias"]).view({4096, 8, 32});
  const torch::Tensor k = torch::linear(h.roll(1, 0), params["block0_k.weight"]).view({4096, 8, 32});
  const double std = ((q * k).sum(-1) / 32.0).std().item<double>();
  CHECK(std > 0.0030);
  CHECK(std < 0.0040);
}

TEST_CASE("policy: input projection and the post-block linear layer are fan-in initialised", "[txl][release]") {
  cec::models::CecPolicy policy(cec::models::CecPolicyOptions::maze());
  auto params = policy->named_parameters();
  CHECK(std::abs(row_norm_mean(params["in_proj.weight"]) - 1.0) < 1e-4);
  CHECK(params["in_proj.bias"].abs().max().item<double>() == 0.0);
  CHECK(std::abs(row_norm_mean(params["post_linear.weight"]) - 1.0) < 1e-4);
  CHECK_FALSE(params.contains("post_linear.bias"));  // its LayerNorm comes first (release)
}
