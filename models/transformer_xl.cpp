// Transformer-XL backbone: chunk forward (autograd, band attention kernel), one-step inference
// (raw kernels over a ring-buffer memory) and the dense-mask reference pass used by the tests.
#include "models/transformer_xl.h"

#include <ATen/Parallel.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "cec/core/error.h"
#include "models/fan_in_init.h"
#include "models/layer_norm.h"
#include "models/kernels/band_attention.h"
#include "models/kernels/step_kernels.h"
#include "models/script_writer.h"

namespace cec::models {
namespace {

constexpr float kLnEps = 1e-5f;
// From this many rows on, a step's linear layers run as BLAS matrix products (which amortise the
// weights over the rows) instead of the matrix-vector kernels (fp16 weights with
// CEC_FAST_KERNELS=1, else fp32 AVX2).
constexpr int64_t kBlasRows = 8;

void validate(const TransformerXLOptions& o) {
  const std::string where = "TransformerXLOptions";
  auto positive = [&](const char* key, int64_t v) {
    if (v < 1) fail_input(where, key, "a positive integer", std::to_string(v));
  };
  positive("hidden", o.hidden());
  positive("layers", o.layers());
  positive("heads", o.heads());
  positive("pointwise_ratio", o.pointwise_ratio());
  positive("context_len", o.context_len());
  positive("n_rel_basis", o.n_rel_basis());
  if (o.hidden() % o.heads() != 0)
    fail_input(where, "hidden", "a multiple of heads (" + std::to_string(o.heads()) + ")", std::to_string(o.hidden()));
  if (o.max_len() < 1)
    fail_input(where, "memory_size", "greater than context_len (" + std::to_string(o.context_len()) + ")",
               std::to_string(o.memory_size()));
}

// A ring-buffer tensor [B, M, ...] rotated so that its oldest slot comes first.
torch::Tensor linearize(const torch::Tensor& ring, int64_t offset) {
  if (offset == 0) return ring;
  const int64_t m = ring.size(1);
  return torch::cat({ring.narrow(1, offset, m - offset), ring.narrow(1, 0, offset)}, 1);
}

}  // namespace

TxlState TxlState::clone() const {
  TxlState s;
  for (const auto& k : k_bmd) s.k_bmd.push_back(k.clone());
  for (const auto& v : v_bmd) s.v_bmd.push_back(v.clone());
  s.valid_bm = valid_bm.clone();
  s.offset = offset;
  return s;
}

// fp16 copies of the weights for step(), rebuilt whenever a parameter was changed (detected via the
// tensors' version counters, which every in-place update such as an optimiser step bumps). A
// built set of copies is immutable and shared: threads stepping one module each take the current
// set under the mutex, so a rebuild never changes weights another thread is reading.
struct TransformerXLImpl::InferenceCache {
  struct Mat {
    torch::Tensor w32_oi, w16_oi, bias_o;  // bias_o may be undefined
  };
  struct LayerMats {
    Mat qkvr, proj, w1, w2;
  };
  struct Weights {
    std::vector<std::pair<const void*, int64_t>> signature;
    std::vector<LayerMats> layers;
  };
  std::mutex mu;
  std::shared_ptr<const Weights> weights;
};

namespace {

using Mat = TransformerXLImpl::InferenceCache::Mat;

Mat make_mat(torch::Tensor w32, torch::Tensor bias) {
  Mat m;
  m.w32_oi = w32.detach().to(torch::kFloat).contiguous();
  m.w16_oi = m.w32_oi.to(torch::kHalf).contiguous();
  if (bias.defined()) m.bias_o = bias.detach().to(torch::kFloat).contiguous();
  return m;
}

// y_bo (+)= x_bi W^T + b (then ReLU) for one step's rows.
void step_linear(const Mat& m, const float* x_bi, float* y_bo, int64_t B, bool accumulate, bool relu) {
  const int64_t O = m.w32_oi.size(0), I = m.w32_oi.size(1);
  if (kernels::fp16_step_enabled() && I % 16 == 0 && B < kBlasRows) {
    kernels::linear_f16(reinterpret_cast<const uint16_t*>(m.w16_oi.data_ptr<at::Half>()),
                        m.bias_o.defined() ? m.bias_o.data_ptr<float>() : nullptr, x_bi, y_bo, B, O, I, accumulate,
                        relu);
    return;
  }
  if (kernels::fp32_isa() == kernels::Fp32Isa::avx2 && I % 8 == 0 && B < kBlasRows) {
    kernels::linear_f32(m.w32_oi.data_ptr<float>(), m.bias_o.defined() ? m.bias_o.data_ptr<float>() : nullptr, x_bi,
                        y_bo, B, O, I, accumulate, relu);
    return;
  }
  const auto opts = torch::TensorOptions().dtype(torch::kFloat);
  const torch::Tensor x = torch::from_blob(const_cast<float*>(x_bi), {B, I}, opts);
  torch::Tensor y = torch::from_blob(y_bo, {B, O}, opts);
  torch::Tensor r = torch::mm(x, m.w32_oi.t());
  if (m.bias_o.defined()) r += m.bias_o;
  if (accumulate) r += y;
  if (relu) r.relu_();
  y.copy_(r);
}

}  // namespace

namespace {
// Row norms of the release's initialisation for a net of `layers` blocks (the public CEC
// release's fan-in init; the 4-block values are the release's measured ones, which the tests
// check as literals).
struct InitNorms {
  double q, k, v, proj, rel, w1, w2;
};

InitNorms release_init_norms(int64_t layers) {
  // The release's block init scale is n_block^-0.5; the pointwise output layer and the attention
  // layer get init_scale * 2^-0.5 (two residual branches per block), the attention's value and
  // output projections the square root of that. Queries, keys and the relative-bias coefficients
  // have fixed norms. For 4 blocks: q 0.1, k 0.2, v 0.595, proj 0.595, rel 0.1, W1 1, W2 0.354.
  const double branch = std::pow(static_cast<double>(layers), -0.5) * std::sqrt(0.5);
  return InitNorms{0.1, 0.2, std::sqrt(branch), std::sqrt(branch), 0.1, 1.0, branch};
}
}  // namespace

TransformerXLImpl::TransformerXLImpl(TransformerXLOptions options)
    : options_(std::move(options)), inference_(std::make_shared<InferenceCache>()) {
  validate(options_);
  const int64_t d = options_.hidden(), f = d * options_.pointwise_ratio();
  const int64_t nrel = options_.n_rel_basis() * options_.heads();
  const InitNorms norms = release_init_norms(options_.layers());
  using torch::nn::LayerNormOptions;
  using torch::nn::LinearOptions;
  for (int64_t l = 0; l < options_.layers(); ++l) {
    const std::string p = "block" + std::to_string(l) + "_";
    Layer L;
    L.ln_pre = register_module(p + "ln_pre", torch::nn::LayerNorm(LayerNormOptions({d})));
    L.ln_attn = register_module(p + "ln_attn", torch::nn::LayerNorm(LayerNormOptions({d})));
    // As the release (VPT): queries and the output projection have biases, keys and values do not.
    L.q = register_module(p + "q", torch::nn::Linear(LinearOptions(d, d)));
    L.k = register_module(p + "k", torch::nn::Linear(LinearOptions(d, d).bias(false)));
    L.v = register_module(p + "v", torch::nn::Linear(LinearOptions(d, d).bias(false)));
    L.proj = register_module(p + "proj", torch::nn::Linear(LinearOptions(d, d)));
    L.rel = register_module(p + "rel", torch::nn::Linear(LinearOptions(d, nrel)));
    L.ln_mlp = register_module(p + "ln_mlp", torch::nn::LayerNorm(LayerNormOptions({d})));
    // The release's first pointwise layer gets `bias = norm is None`: its LayerNorm comes first.
    L.w1 = register_module(p + "w1", torch::nn::Linear(LinearOptions(d, f).bias(false)));
    L.w2 = register_module(p + "w2", torch::nn::Linear(LinearOptions(f, d)));
    fan_in_init(L.q, norms.q);
    fan_in_init(L.k, norms.k);
    fan_in_init(L.v, norms.v);
    fan_in_init(L.proj, norms.proj);
    fan_in_init(L.rel, norms.rel);
    fan_in_init(L.w1, norms.w1);
    fan_in_init(L.w2, norms.w2);
    // Basis of the relative bias: N(0, 0.2^2) (our choice; docs/transformer_xl.md).
    L.rel_basis_nm = register_parameter(p + "rel_basis", torch::randn({options_.n_rel_basis(), options_.max_len()}) * 0.2);
    layers_.push_back(L);
  }
}

TxlState TransformerXLImpl::initial_state(int64_t batch, torch::Device device) const {
  cec::check(batch >= 1, "TransformerXL::initial_state: batch must be >= 1");
  const auto opts = torch::TensorOptions().dtype(layers_[0].q->weight.scalar_type()).device(device);
  TxlState s;
  for (int64_t l = 0; l < options_.layers(); ++l) {
    s.k_bmd.push_back(torch::zeros({batch, options_.max_len(), options_.hidden()}, opts));
    s.v_bmd.push_back(torch::zeros({batch, options_.max_len(), options_.hidden()}, opts));
  }
  s.valid_bm = torch::zeros({batch, options_.max_len()}, opts.dtype(torch::kBool));
  return s;
}

std::pair<torch::Tensor, TxlState> TransformerXLImpl::forward(const torch::Tensor& x_btd, const torch::Tensor& first_bt,
                                                               const TxlState& state) {
  const int64_t D = options_.hidden(), M = options_.max_len();
  cec::check(x_btd.dim() == 3 && x_btd.size(2) == D,
             "TransformerXL::forward: x must be [B, T, " + std::to_string(D) + "]");
  const int64_t B = x_btd.size(0), T = x_btd.size(1);
  cec::check(T >= 1 && T <= options_.context_len(),
             "TransformerXL::forward: chunk length must be in [1, context_len], got " + std::to_string(T));
  cec::check(first_bt.dim() == 2 && first_bt.size(0) == B && first_bt.size(1) == T,
             "TransformerXL::forward: first must be [B, T]");
  cec::check(state.valid_bm.defined() && state.batch() == B && static_cast<int64_t>(state.k_bmd.size()) == options_.layers(),
             "TransformerXL::forward: state does not match the batch or the layer count");

  const auto lopts = torch::TensorOptions().dtype(torch::kLong).device(x_btd.device());
  const torch::Tensor first = first_bt.to(torch::kBool);
  // Visible keys of query i (key index M + i) start at lo_bt = max(i + 1, first valid memory slot,
  // M + position of the last `first` at or before i). Invalid slots are always the oldest run.
  const torch::Tensor valid = linearize(state.valid_bm, state.offset);
  const torch::Tensor trailing_b = valid.flip({1}).to(torch::kLong).cumprod(1).sum(1);
  const torch::Tensor memstart_b = M - trailing_b;
  const torch::Tensor pos_t = torch::arange(T, lopts);
  const torch::Tensor lastfirst_bt =
      std::get<0>(torch::where(first, pos_t.unsqueeze(0) + M, torch::zeros({}, lopts)).cummax(1));
  const torch::Tensor lo_bt = torch::maximum(torch::maximum(pos_t.unsqueeze(0) + 1, memstart_b.unsqueeze(1)), lastfirst_bt);

  torch::Tensor x = x_btd;
  TxlState out;
  for (int64_t l = 0; l < options_.layers(); ++l) {
    Layer& L = layers_[l];
    x = deterministic_layer_norm(L.ln_pre, x);
    const torch::Tensor h = deterministic_layer_norm(L.ln_attn, x);
    const torch::Tensor k_bLd = torch::cat({linearize(state.k_bmd[l], state.offset), L.k(h)}, 1);
    const torch::Tensor v_bLd = torch::cat({linearize(state.v_bmd[l], state.offset), L.v(h)}, 1);
    const torch::Tensor a = kernels::band_attention(L.q(h), k_bLd, v_bLd, L.rel(h), L.rel_basis_nm, lo_bt, options_.heads());
    x = x + L.proj(a);
    x = x + torch::relu(L.w2(torch::relu(L.w1(deterministic_layer_norm(L.ln_mlp, x)))));
    torch::Tensor k_new = k_bLd.narrow(1, T, M), v_new = v_bLd.narrow(1, T, M);
    if (options_.detach_memory()) {
      k_new = k_new.detach();
      v_new = v_new.detach();
    }
    out.k_bmd.push_back(k_new);
    out.v_bmd.push_back(v_new);
  }
  // The new memory holds keys T .. T + M - 1 of [memory ++ chunk]; those before the last `first`
  // (or still unwritten) stay invalid.
  const torch::Tensor keystart_b = torch::maximum(memstart_b, lastfirst_bt.select(1, T - 1));
  out.valid_bm = (torch::arange(T, T + M, lopts).unsqueeze(0) >= keystart_b.unsqueeze(1));
  out.offset = 0;
  return {x, out};
}

torch::Tensor TransformerXLImpl::step(const torch::Tensor& x_bd, const torch::Tensor& first_b, TxlState& state) {
  const int64_t D = options_.hidden(), M = options_.max_len(), H = options_.heads();
  const int64_t F = D * options_.pointwise_ratio(), NR = H * options_.n_rel_basis();
  cec::check(x_bd.dim() == 2 && x_bd.size(1) == D, "TransformerXL::step: x must be [B, " + std::to_string(D) + "]");
  const int64_t B = x_bd.size(0);
  cec::check(first_b.dim() == 1 && first_b.size(0) == B, "TransformerXL::step: first must be [B]");
  cec::check(state.valid_bm.defined() && state.batch() == B && static_cast<int64_t>(state.k_bmd.size()) == options_.layers(),
             "TransformerXL::step: state does not match the batch or the layer count");
  torch::NoGradGuard no_grad;
  if (!x_bd.device().is_cpu() || x_bd.scalar_type() != torch::kFloat || state.k_bmd[0].scalar_type() != torch::kFloat) {
    auto [y, next] = forward(x_bd.unsqueeze(1), first_b.unsqueeze(1), state);
    state = next;
    return y.squeeze(1);
  }

  // Refresh the weight copies if any parameter changed since the last step.
  InferenceCache& C = *inference_;
  std::vector<std::pair<const void*, int64_t>> sig;
  for (const auto& p : parameters()) sig.emplace_back(p.data_ptr(), p._version());
  std::shared_ptr<const InferenceCache::Weights> weights;
  {
    std::lock_guard<std::mutex> lock(C.mu);
    if (!C.weights || sig != C.weights->signature) {
      auto fresh = std::make_shared<InferenceCache::Weights>();
      for (auto& L : layers_) {
        InferenceCache::LayerMats m;
        const torch::Tensor zeros = torch::zeros({2 * D});
        m.qkvr = make_mat(torch::cat({L.q->weight, L.k->weight, L.v->weight, L.rel->weight}, 0),
                          torch::cat({L.q->bias, zeros, L.rel->bias}, 0));
        m.proj = make_mat(L.proj->weight, L.proj->bias);
        m.w1 = make_mat(L.w1->weight, torch::Tensor());
        m.w2 = make_mat(L.w2->weight, L.w2->bias);
        fresh->layers.push_back(std::move(m));
      }
      fresh->signature = std::move(sig);
      C.weights = std::move(fresh);
    }
    weights = C.weights;
  }

  for (int64_t l = 0; l < options_.layers(); ++l) {
    if (!state.k_bmd[l].is_contiguous()) state.k_bmd[l] = state.k_bmd[l].contiguous();
    if (!state.v_bmd[l].is_contiguous()) state.v_bmd[l] = state.v_bmd[l].contiguous();
  }
  if (!state.valid_bm.is_contiguous()) state.valid_bm = state.valid_bm.contiguous();
  const torch::Tensor xin = x_bd.contiguous();
  const torch::Tensor first = first_b.to(torch::kBool).contiguous();

  // The new step overwrites the oldest slot; a `first` row forgets all other slots.
  const int64_t w = state.offset;
  bool* valid = state.valid_bm.data_ptr<bool>();
  const bool* first_p = first.data_ptr<bool>();
  for (int64_t b = 0; b < B; ++b) {
    if (first_p[b]) std::fill(valid + b * M, valid + (b + 1) * M, false);
    valid[b * M + w] = true;
  }

  const int64_t QW = 3 * D + NR;
  // Scratch of one step, per thread (grown on demand, reused by the thread's later steps).
  thread_local std::vector<float> buf;
  buf.resize(static_cast<size_t>(B * (D + QW + D + F + D) + H * M * 2));
  float* hbuf = buf.data();
  float* qkvr = hbuf + B * D;
  float* att = qkvr + B * QW;
  float* mid = att + B * D;
  float* branch = mid + B * F;
  float* bias_hm = branch + B * D;
  float* scratch_hm = bias_hm + H * M;

  torch::Tensor y = xin.clone();
  float* yp = y.data_ptr<float>();

  const float scale = 1.0f / static_cast<float>(D / H);
  for (int64_t l = 0; l < options_.layers(); ++l) {
    Layer& L = layers_[l];
    const InferenceCache::LayerMats& m = weights->layers[l];
    const float* gp = L.ln_pre->weight.data_ptr<float>();
    const float* bp = L.ln_pre->bias.data_ptr<float>();
    // In place: the kernel reads the whole row (mean, variance) before writing it.
    for (int64_t b = 0; b < B; ++b) kernels::layer_norm_row(yp + b * D, gp, bp, yp + b * D, D, kLnEps);
    const float* ga = L.ln_attn->weight.data_ptr<float>();
    const float* ba = L.ln_attn->bias.data_ptr<float>();
    for (int64_t b = 0; b < B; ++b) kernels::layer_norm_row(yp + b * D, ga, ba, hbuf + b * D, D, kLnEps);
    step_linear(m.qkvr, hbuf, qkvr, B, false, false);
    float* kmem = state.k_bmd[l].data_ptr<float>();
    float* vmem = state.v_bmd[l].data_ptr<float>();
    const float* basis = L.rel_basis_nm.data_ptr<float>();
    // Rows are independent and each reads its own memory (the traffic that bounds batched
    // evaluation), so they are spread over the threads; one row stays on the calling thread.
    auto attend_rows = [&](int64_t begin, int64_t end, float* bias_buf, float* scratch_buf) {
      for (int64_t b = begin; b < end; ++b) {
        const float* row = qkvr + b * QW;
        float* kb = kmem + b * M * D;
        float* vb = vmem + b * M * D;
        std::copy(row + D, row + 2 * D, kb + w * D);
        std::copy(row + 2 * D, row + 3 * D, vb + w * D);
        kernels::rel_bias(row + 3 * D, basis, H, options_.n_rel_basis(), M, bias_buf);
        kernels::attend_ring(row, kb, vb, valid + b * M, bias_buf, M, D, H, w, scale, att + b * D, scratch_buf);
      }
    };
    if (B == 1) {
      attend_rows(0, 1, bias_hm, scratch_hm);
    } else {
      at::parallel_for(0, B, 1, [&](int64_t begin, int64_t end) {
        std::vector<float> local(static_cast<size_t>(2 * H * M));
        attend_rows(begin, end, local.data(), local.data() + H * M);
      });
    }
    step_linear(m.proj, att, yp, B, true, false);
    const float* gm = L.ln_mlp->weight.data_ptr<float>();
    const float* bm = L.ln_mlp->bias.data_ptr<float>();
    for (int64_t b = 0; b < B; ++b) kernels::layer_norm_row(yp + b * D, gm, bm, hbuf + b * D, D, kLnEps);
    step_linear(m.w1, hbuf, mid, B, false, true);
    step_linear(m.w2, mid, branch, B, false, true);  // the release's ReLU after W2, then the residual add
    for (int64_t i = 0; i < B * D; ++i) yp[i] += branch[i];
  }
  state.offset = (w + 1) % M;
  return y;
}

torch::Tensor TransformerXLImpl::forward_reference(const torch::Tensor& x_bLd, const torch::Tensor& first_bL) {
  const int64_t D = options_.hidden(), M = options_.max_len(), H = options_.heads(), dh = D / H;
  const int64_t n = options_.n_rel_basis();
  cec::check(x_bLd.dim() == 3 && x_bLd.size(2) == D, "TransformerXL::forward_reference: x must be [B, L, D]");
  const int64_t B = x_bLd.size(0), L = x_bLd.size(1);
  cec::check(first_bL.dim() == 2 && first_bL.size(0) == B && first_bL.size(1) == L,
             "TransformerXL::forward_reference: first must be [B, L]");
  const auto lopts = torch::TensorOptions().dtype(torch::kLong).device(x_bLd.device());
  const torch::Tensor i_L = torch::arange(L, lopts);
  const torch::Tensor offset_LL = i_L.unsqueeze(1) - i_L.unsqueeze(0);  // query i minus key j
  const torch::Tensor band_LL = (offset_LL >= 0) & (offset_LL < M);
  const torch::Tensor segstart_bL =
      std::get<0>(torch::where(first_bL.to(torch::kBool), i_L.unsqueeze(0), torch::zeros({}, lopts)).cummax(1));
  const torch::Tensor mask_bLL = band_LL.unsqueeze(0) & (i_L.view({1, 1, L}) >= segstart_bL.unsqueeze(2));
  const torch::Tensor gather_LL = offset_LL.clamp(0, M - 1);

  auto heads_of = [&](const torch::Tensor& t, int64_t width) {  // [B, L, H*width] -> [B, H, L, width]
    return t.view({B, L, H, width}).permute({0, 2, 1, 3});
  };
  torch::Tensor x = x_bLd;
  for (auto& Lr : layers_) {
    x = Lr.ln_pre(x);
    const torch::Tensor h = Lr.ln_attn(x);
    const torch::Tensor q = heads_of(Lr.q(h), dh), k = heads_of(Lr.k(h), dh), v = heads_of(Lr.v(h), dh);
    const torch::Tensor r_bhLn = heads_of(Lr.rel(h), n);
    const torch::Tensor rb_bhLm = torch::matmul(r_bhLn, Lr.rel_basis_nm);  // bias at each offset
    const torch::Tensor bias_bhLL = rb_bhLm.gather(3, gather_LL.expand({B, H, L, L}));
    torch::Tensor logits = torch::matmul(q, k.transpose(2, 3)) / static_cast<double>(dh) + bias_bhLL;
    logits = logits.masked_fill(~mask_bLL.unsqueeze(1), -std::numeric_limits<double>::infinity());
    const torch::Tensor a = torch::matmul(torch::softmax(logits, 3), v).permute({0, 2, 1, 3}).reshape({B, L, D});
    x = x + Lr.proj(a);
    x = x + torch::relu(Lr.w2(torch::relu(Lr.w1(Lr.ln_mlp(x)))));
  }
  return x;
}

void transformer_xl_script(script::Writer& W, const TransformerXLOptions& t, const std::string& name,
                           const std::string& path) {
  using script::layer_norm;
  using script::linear;
  const int64_t M = t.max_len(), D = t.hidden(), H = t.heads(), dh = D / H, n = t.n_rel_basis();
  const std::string Ms = std::to_string(M), Ds = std::to_string(D), Hs = std::to_string(H), dhs = std::to_string(dh);
  const std::string i64 = script::code(script::kInt64);
  W.line(0, "def " + name +
                "(self, x: Tensor, first: Tensor, state: Dict[str, Tensor], inplace: bool) -> Tuple[Tensor, Dict[str, Tensor]]:");
  W.line(1, "# models/transformer_xl step(): the new step overwrites ring slot w (the oldest), a `first`");
  W.line(1, "# row forgets every other slot; slot s is (w - s) mod M steps old. Unless inplace, the");
  W.line(1, "# state's tensors are copied first (the memory is then a pure input).");
  W.line(1, "B = x.size(0)");
  W.line(1, "w = int(state[\"offset\"])");
  W.line(1, "valid = state[\"valid\"] if inplace else state[\"valid\"].clone()");
  W.line(1, "valid.masked_fill_(first.unsqueeze(1), 0)");
  W.line(1, "valid.select(1, w).fill_(1)");
  W.line(1, "hidden_mask = valid.logical_not().unsqueeze(1)");
  W.line(1, "age = torch.remainder(torch.arange(" + Ms + ", dtype=" + i64 + ", device=x.device).neg() + w, " + Ms + ")");
  for (int64_t l = 0; l < t.layers(); ++l) {
    const std::string p = path + ".block" + std::to_string(l) + "_", ls = std::to_string(l);
    W.line(1, "# block " + ls + " (release: LN_pre replaces the residual stream; ReLU after W2)");
    W.line(1, "x = " + layer_norm(W, "x", p + "ln_pre", D));
    W.line(1, "h = " + layer_norm(W, "x", p + "ln_attn", D));
    W.line(1, "k_" + ls + " = state[\"k_" + ls + "\"] if inplace else state[\"k_" + ls + "\"].clone()");
    W.line(1, "v_" + ls + " = state[\"v_" + ls + "\"] if inplace else state[\"v_" + ls + "\"].clone()");
    W.line(1, "k_" + ls + ".select(1, w).copy_(" + linear(W, "h", p + "k") + ")");
    W.line(1, "v_" + ls + ".select(1, w).copy_(" + linear(W, "h", p + "v") + ")");
    W.line(1, "q = " + linear(W, "h", p + "q") + ".reshape([B, " + Hs + ", " + dhs + ", 1])");
    W.line(1, "rel = " + linear(W, "h", p + "rel") + ".reshape([B, " + Hs + ", " + std::to_string(n) + "])");
    W.line(1, "bias = torch.matmul(rel, " + W.w(p + "rel_basis") + ").index_select(2, age)");
    W.line(1, "keys = k_" + ls + ".reshape([B, " + Ms + ", " + Hs + ", " + dhs + "]).transpose(1, 2)");
    W.line(1, "logits = torch.matmul(keys, q).squeeze(3) / " + script::num(static_cast<double>(dh)) + " + bias");
    W.line(1, "probs = torch.softmax(logits.masked_fill(hidden_mask, float(\"-inf\")), 2)");
    W.line(1, "values = v_" + ls + ".reshape([B, " + Ms + ", " + Hs + ", " + dhs + "]).transpose(1, 2)");
    W.line(1, "att = torch.matmul(probs.unsqueeze(2), values).reshape([B, " + Ds + "])");
    W.line(1, "x = x + " + linear(W, "att", p + "proj"));
    W.line(1, "x = x + torch.relu(" +
                  linear(W, "torch.relu(" + linear(W, layer_norm(W, "x", p + "ln_mlp", D), p + "w1") + ")", p + "w2") + ")");
  }
  std::string dict = "{";
  for (int64_t l = 0; l < t.layers(); ++l) {
    const std::string ls = std::to_string(l);
    dict += "\"k_" + ls + "\": k_" + ls + ", \"v_" + ls + "\": v_" + ls + ", ";
  }
  dict += "\"valid\": valid, \"offset\": offset}";
  W.line(1, "if inplace:");
  W.line(2, "offset = state[\"offset\"].fill_((w + 1) % " + Ms + ")");
  W.line(1, "else:");
  W.line(2, "offset = torch.tensor((w + 1) % " + Ms + ", dtype=" + i64 + ", device=state[\"offset\"].device)");
  W.line(1, "new_state: Dict[str, Tensor] = " + dict);
  W.line(1, "return x, new_state");
  W.blank();
}

}  // namespace cec::models
