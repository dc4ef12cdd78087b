// Layer normalisation with a thread-count-independent backward (see layer_norm.h).
#include "models/layer_norm.h"

namespace cec::models {

namespace {

class LayerNormFn : public torch::autograd::Function<LayerNormFn> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x, const torch::Tensor& weight,
                               const torch::Tensor& bias, double eps) {
    const int64_t d = weight.size(0);
    auto [y, mean, rstd] = at::native_layer_norm(x, {d}, weight, bias, eps);
    ctx->save_for_backward({x, weight, mean, rstd});
    return y;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &x = saved[0], &weight = saved[1], &mean = saved[2], &rstd = saved[3];
    const torch::Tensor g = grads[0].contiguous();
    const int64_t d = weight.size(0);
    const torch::Tensor dx =
        std::get<0>(at::native_layer_norm_backward(g, x, {d}, mean, rstd, weight, {}, {true, false, false}));
    // Sums over rows: each output element is reduced by one thread in one order (ATen splits a
    // reduction over the kept dimension), whatever the thread count.
    const torch::Tensor x_hat = (x - mean) * rstd;
    const torch::Tensor g_rows = g.reshape({-1, d});
    const torch::Tensor dweight = (g_rows * x_hat.reshape({-1, d})).sum(0);
    const torch::Tensor dbias = g_rows.sum(0);
    return {dx, dweight, dbias, torch::Tensor()};
  }
};

}  // namespace

torch::Tensor deterministic_layer_norm(const torch::nn::LayerNorm& ln, const torch::Tensor& x) {
  const auto& o = ln->options;
  TORCH_CHECK(o.normalized_shape().size() == 1 && o.elementwise_affine(),
              "models::deterministic_layer_norm: one normalised dimension with weight and bias");
  if (!torch::GradMode::is_enabled()) return at::layer_norm(x, o.normalized_shape(), ln->weight, ln->bias, o.eps());
  return LayerNormFn::apply(x, ln->weight, ln->bias, o.eps());
}

}  // namespace cec::models
