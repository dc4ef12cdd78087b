// Invariants of the Transformer-XL memory: chunked processing equals one dense band-masked pass
// (outputs and gradients), `first` resets, the empty cache is never read, detach, the step path.
#include <torch/script.h>
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <thread>
#include <vector>

#include "cec/core/error.h"
#include "models/kernels/step_kernels.h"
#include "models/script_writer.h"
#include "models/transformer_xl.h"
#include "script_parity.h"

using cec::models::TransformerXL;
using cec::models::TransformerXLOptions;
using cec::models::TxlState;
using cec::models::transformer_xl_script;
namespace script = cec::models::script;

namespace {

// Small dims: max_len 5 is shorter than some chunks and longer than others.
TransformerXLOptions small_options() {
  return TransformerXLOptions().hidden(12).layers(2).heads(3).pointwise_ratio(2).context_len(7).memory_size(12).n_rel_basis(3);
}

TransformerXL make_model(const TransformerXLOptions& o, torch::Dtype dtype, uint64_t seed) {
  torch::manual_seed(seed);
  TransformerXL m(o);
  m->to(dtype);
  return m;
}

// Runs the sequence chunk by chunk with the memory carried along.
torch::Tensor run_chunked(TransformerXL& m, const torch::Tensor& x_bLd, const torch::Tensor& first_bL, int64_t chunk,
                          TxlState state) {
  std::vector<torch::Tensor> ys;
  for (int64_t t = 0; t < x_bLd.size(1); t += chunk) {
    const int64_t len = std::min(chunk, x_bLd.size(1) - t);
    auto [y, next] = m->forward(x_bLd.narrow(1, t, len), first_bL.narrow(1, t, len), state);
    ys.push_back(y);
    state = next;
  }
  return torch::cat(ys, 1);
}

std::vector<torch::Tensor> grads_of(TransformerXL& m, const torch::Tensor& loss) {
  for (auto& p : m->parameters()) p.mutable_grad() = torch::Tensor();
  loss.backward();
  std::vector<torch::Tensor> g;
  for (auto& p : m->parameters()) g.push_back(p.grad().clone());
  return g;
}

double max_abs_diff(const torch::Tensor& a, const torch::Tensor& b) { return (a - b).abs().max().item<double>(); }

}  // namespace

TEST_CASE("chunked forward with memory equals the dense band-masked pass, outputs and gradients", "[txl]") {
  const auto o = small_options();
  auto m = make_model(o, torch::kDouble, 1);
  const int64_t B = 2, L = 17;  // 17 is not a multiple of any chunk length below except 1
  torch::manual_seed(2);
  const torch::Tensor x = torch::randn({B, L, o.hidden()}, torch::kDouble);
  const torch::Tensor w = torch::randn({B, L, o.hidden()}, torch::kDouble);
  torch::Tensor first = torch::zeros({B, L}, torch::kBool);
  first[0][0] = true;
  first[1][9] = true;  // a reset in the middle of row 1

  const torch::Tensor y_ref = m->forward_reference(x, first);
  const auto g_ref = grads_of(m, (y_ref * w).sum());
  for (int64_t chunk : {1, 3, 5, 7}) {
    INFO("chunk " << chunk);
    const torch::Tensor y = run_chunked(m, x, first, chunk, m->initial_state(B));
    CHECK(max_abs_diff(y, y_ref) < 1e-10);
    const auto g = grads_of(m, (y * w).sum());
    REQUIRE(g.size() == g_ref.size());
    for (size_t i = 0; i < g.size(); ++i) {
      INFO("parameter " << i);
      CHECK(max_abs_diff(g[i], g_ref[i]) < 1e-10);
    }
  }
}

TEST_CASE("chunked forward matches the reference in float within 1e-5", "[txl]") {
  const auto o = small_options();
  auto m = make_model(o, torch::kFloat, 3);
  torch::manual_seed(4);
  const torch::Tensor x = torch::randn({3, 20, o.hidden()});
  const torch::Tensor first = torch::rand({3, 20}) < 0.1;
  const torch::Tensor y_ref = m->forward_reference(x, first);
  const auto g_ref = grads_of(m, y_ref.pow(2).sum());
  const torch::Tensor y = run_chunked(m, x, first, 6, m->initial_state(3));
  CHECK(max_abs_diff(y, y_ref) < 1e-5);
  const auto g = grads_of(m, y.pow(2).sum());
  for (size_t i = 0; i < g.size(); ++i) CHECK(max_abs_diff(g[i], g_ref[i]) < 1e-5 * (1 + g_ref[i].abs().max().item<double>()));
}

TEST_CASE("a first flag in the middle of a chunk gives the outputs of a fresh run", "[txl]") {
  const auto o = small_options();
  auto m = make_model(o, torch::kDouble, 5);
  torch::manual_seed(6);
  const int64_t L = 16, s = 8;
  const torch::Tensor x = torch::randn({1, L, o.hidden()}, torch::kDouble);
  torch::Tensor first = torch::zeros({1, L}, torch::kBool);
  first[0][s] = true;
  torch::NoGradGuard no_grad;
  const torch::Tensor y = run_chunked(m, x, first, 5, m->initial_state(1));  // s = 8 is inside chunk [5, 10)
  const torch::Tensor fresh = run_chunked(m, x.narrow(1, s, L - s), first.narrow(1, s, L - s), 5, m->initial_state(1));
  CHECK(max_abs_diff(y.narrow(1, s, L - s), fresh) < 1e-12);
  // Before the flag the history matters, so the outputs there differ from a run started at 4.
  const torch::Tensor late = run_chunked(m, x.narrow(1, 4, L - 4), first.narrow(1, 4, L - 4), 5, m->initial_state(1));
  CHECK(max_abs_diff(y.narrow(1, 4, 4), late.narrow(1, 0, 4)) > 1e-6);
}

TEST_CASE("the initial cache is never attended and fills slot by slot", "[txl]") {
  const auto o = small_options();
  auto m = make_model(o, torch::kDouble, 7);
  torch::manual_seed(8);
  const torch::Tensor x = torch::randn({2, 9, o.hidden()}, torch::kDouble);
  const torch::Tensor first = torch::zeros({2, 9}, torch::kBool);
  TxlState zero = m->initial_state(2);
  TxlState junk = zero.clone();
  for (auto& k : junk.k_bmd) k.normal_(0, 100);
  for (auto& v : junk.v_bmd) v.normal_(0, 100);
  torch::NoGradGuard no_grad;
  auto [y0, s0] = m->forward(x.narrow(1, 0, 3), first.narrow(1, 0, 3), zero);
  auto [y1, s1] = m->forward(x.narrow(1, 0, 3), first.narrow(1, 0, 3), junk);
  CHECK(torch::equal(y0, y1));
  CHECK(s0.valid_bm.sum().item<int64_t>() == 2 * 3);  // 3 of the 5 slots filled per row
  CHECK(torch::equal(s0.valid_bm[0], torch::tensor({false, false, true, true, true})));
  // Junk in still-invalid slots of a later state is not read either.
  TxlState s0_junk = s0.clone();
  for (auto& k : s0_junk.k_bmd) k.narrow(1, 0, 2).normal_(0, 100);
  auto [y2, n2] = m->forward(x.narrow(1, 3, 4), first.narrow(1, 3, 4), s0);
  auto [y3, n3] = m->forward(x.narrow(1, 3, 4), first.narrow(1, 3, 4), s0_junk);
  CHECK(torch::equal(y2, y3));
}

TEST_CASE("detach_memory stops the gradient between chunks", "[txl]") {
  for (bool detach : {false, true}) {
    auto o = small_options().detach_memory(detach);
    auto m = make_model(o, torch::kDouble, 9);
    torch::manual_seed(10);
    torch::Tensor x = torch::randn({1, 10, o.hidden()}, torch::kDouble).requires_grad_(true);
    const torch::Tensor first = torch::zeros({1, 10}, torch::kBool);
    auto [y1, s1] = m->forward(x.narrow(1, 0, 5), first.narrow(1, 0, 5), m->initial_state(1));
    auto [y2, s2] = m->forward(x.narrow(1, 5, 5), first.narrow(1, 5, 5), s1);
    y2.sum().backward();
    const double g_first_chunk = x.grad().narrow(1, 0, 5).abs().max().item<double>();
    INFO("detach " << detach);
    if (detach)
      CHECK(g_first_chunk == 0.0);
    else
      CHECK(g_first_chunk > 1e-6);
  }
}

TEST_CASE("one-step inference equals the chunk forward, with resets and the ring offset", "[txl]") {
  // Batch 2 runs the matrix-vector kernels (fp16 with CEC_FAST_KERNELS=1 on AVX-512, else fp32),
  // batch 8 the BLAS products; each under every fp32 body this CPU has (portable, AVX2 + FMA).
  namespace k = cec::models::kernels;
  const auto o = TransformerXLOptions().hidden(32).layers(2).heads(2).pointwise_ratio(2).context_len(8).memory_size(14).n_rel_basis(4);
  auto m = make_model(o, torch::kFloat, 11);
  std::vector<k::Fp32Isa> isas{k::Fp32Isa::portable};
  if (k::cpu_has_avx2()) isas.push_back(k::Fp32Isa::avx2);
  const k::Fp32Isa previous = k::fp32_isa();
  for (const auto isa : isas)
    for (int64_t B : {2, 8}) {
      k::set_fp32_isa(isa);
      INFO(k::fp32_isa_name(isa) << " batch " << B);
      torch::manual_seed(12);
      const int64_t L = 20;
      const torch::Tensor x = torch::randn({B, L, o.hidden()});
      torch::Tensor first = torch::zeros({B, L}, torch::kBool);
      first[0][0] = true;
      first[1][11] = true;
      torch::NoGradGuard no_grad;
      const torch::Tensor y_ref = m->forward_reference(x, first);
      TxlState s = m->initial_state(B);
      std::vector<torch::Tensor> ys;
      for (int64_t t = 0; t < 13; ++t) ys.push_back(m->step(x.select(1, t), first.select(1, t), s));
      CHECK(s.offset == 13 % o.max_len());
      // The rest through the chunk path, from a ring state whose oldest slot is not slot 0.
      auto [tail, next] = m->forward(x.narrow(1, 13, L - 13), first.narrow(1, 13, L - 13), s);
      const torch::Tensor y = torch::cat({torch::stack(ys, 1), tail}, 1);
      const double tol = B < 8 && k::fp16_step_enabled() ? 5e-3 : 1e-4;  // fp16 weights vs fp32
      CHECK(max_abs_diff(y, y_ref) < tol * y_ref.abs().max().item<double>());
    }
  k::set_fp32_isa(previous);
}

TEST_CASE("threads stepping one module with their own states get the single-thread outputs", "[txl]") {
  // Before step() was made thread safe, its scratch buffer and fp16 weight cache were the
  // module's: two threads overwrote each other's intermediate rows. Batch 2 and batch 1 states
  // (different scratch sizes) step concurrently; each must equal the same steps done alone.
  const auto o = TransformerXLOptions().hidden(32).layers(2).heads(2).pointwise_ratio(2).context_len(8).memory_size(14).n_rel_basis(4);
  auto m = make_model(o, torch::kFloat, 21);
  torch::NoGradGuard no_grad;
  const int64_t T = 200;
  std::vector<torch::Tensor> xs;
  for (int64_t B : {2, 1, 2, 1}) {
    torch::manual_seed(30 + B + static_cast<int64_t>(xs.size()));
    xs.push_back(torch::randn({B, T, o.hidden()}));
  }
  auto run = [&](size_t i) {
    const int64_t B = xs[i].size(0);
    TxlState s = m->initial_state(B);
    const torch::Tensor first = torch::zeros({B}, torch::kBool);
    std::vector<torch::Tensor> ys;
    for (int64_t t = 0; t < T; ++t) ys.push_back(m->step(xs[i].select(1, t), first, s));
    return torch::stack(ys, 1);
  };
  std::vector<torch::Tensor> alone;
  for (size_t i = 0; i < xs.size(); ++i) alone.push_back(run(i));
  std::vector<torch::Tensor> together(xs.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < xs.size(); ++i) threads.emplace_back([&, i] { together[i] = run(i); });
  for (auto& t : threads) t.join();
  for (size_t i = 0; i < xs.size(); ++i) CHECK(torch::equal(together[i], alone[i]));
}

TEST_CASE("bad options name the key", "[txl]") {
  CHECK_THROWS_AS(TransformerXL(TransformerXLOptions().context_len(10).memory_size(10)), cec::InputError);
  CHECK_THROWS_WITH(TransformerXL(TransformerXLOptions().hidden(30).heads(8)), Catch::Contains("hidden"));
}

namespace {
// TxlState as the twin's state dictionary (keys of transformer_xl_script).
c10::IValue state_dict(const TxlState& s) {
  c10::Dict<std::string, torch::Tensor> d;
  for (size_t l = 0; l < s.k_bmd.size(); ++l) {
    d.insert("k_" + std::to_string(l), s.k_bmd[l].clone());
    d.insert("v_" + std::to_string(l), s.v_bmd[l].clone());
  }
  d.insert("valid", s.valid_bm.clone());
  d.insert("offset", torch::tensor(s.offset, torch::kInt64).reshape({}));
  return d;
}
}  // namespace

TEST_CASE("transformer-xl: the TorchScript twin equals step(), with resets and the ring wrapping", "[export]") {
  const auto wide = TransformerXLOptions().hidden(20).layers(2).heads(4).pointwise_ratio(3).context_len(8).memory_size(40).n_rel_basis(5);
  for (const auto& o : {small_options(), wide}) {
    torch::manual_seed(10);
    TransformerXL txl(o);
    script::Writer W(*txl, "txl.");
    transformer_xl_script(W, o, "step", "txl");
    auto m = cec::models_test::compile_script(*txl, "txl.", W.str());
    for (int64_t B : {1, 3}) {
      for (bool inplace : {false, true}) {
        TxlState native = txl->initial_state(B);
        c10::IValue state = state_dict(native);
        std::vector<torch::Tensor> ys_native, ys_script;
        for (int64_t t = 0; t < o.max_len() + 4; ++t) {  // past max_len steps: the ring wraps
          const auto x = torch::randn({B, o.hidden()});
          auto first = torch::rand({B}) < 0.15;
          if (t == 0) first.fill_(true);
          ys_native.push_back(txl->step(x, first, native));
          const auto out = m.run_method("step", x, first, state, inplace).toTuple();
          ys_script.push_back(out->elements()[0].toTensor());
          state = out->elements()[1];
        }
        const std::string what = "transformer_xl/h" + std::to_string(o.hidden()) + (inplace ? "/inplace" : "");
        cec::models_test::check_parity(what, torch::stack(ys_native), torch::stack(ys_script));
        const auto d = state.toGenericDict();
        cec::models_test::check_parity(what + "/k_1", native.k_bmd[1], d.at("k_1").toTensor());
        CHECK(torch::equal(native.valid_bm, d.at("valid").toTensor()));
        CHECK(native.offset == d.at("offset").toTensor().item<int64_t>());
      }
    }
  }
}
