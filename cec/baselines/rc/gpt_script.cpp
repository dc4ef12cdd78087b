// TorchScript source of Gpt::forward (gpt.cpp), line for line.
#include "cec/baselines/rc/gpt_script.h"

#include <cmath>
#include <limits>

namespace cec::baselines::rc {

using namespace exporting::script;

void gpt_method(Writer& W, const std::string& name, const std::string& path, const GptOptions& o) {
  const int64_t w = o.width, nh = o.heads, hd = w / nh;
  const std::string ws = std::to_string(w), hs = std::to_string(nh), hds = std::to_string(hd);
  W.line(0, "def " + name + "(self, x: Tensor, key_mask: Tensor, past_k: List[Tensor], past_v: List[Tensor]) -> Tuple[Tensor, List[Tensor], List[Tensor]]:");
  W.line(1, "# cec/baselines/rc/gpt.cpp forward() in eval mode: query i (position P + i) sees key j when");
  W.line(1, "# j <= P + i and key j is real; masked keys get the lowest finite score, future ones -inf.");
  W.line(1, "B = x.size(0)");
  W.line(1, "L = x.size(1)");
  W.line(1, "P = past_k[0].size(2)");
  W.line(1, "q_pos = torch.arange(P, P + L, dtype=" + code(kInt64) + ", device=x.device).view([L, 1])");
  W.line(1, "k_pos = torch.arange(0, P + L, dtype=" + code(kInt64) + ", device=x.device).view([1, P + L])");
  W.line(1, "future = (k_pos <= q_pos).logical_not().view([1, 1, L, P + L])");
  W.line(1, "hidden_key = key_mask.logical_not().view([B, 1, 1, P + L])");
  W.line(1, "x = x + " + W.w(path + ".wpe0"));
  W.line(1, "keys: List[Tensor] = []");
  W.line(1, "values: List[Tensor] = []");
  const double scale = 1.0 / std::sqrt(static_cast<double>(hd));
  for (int64_t l = 0; l < o.layers; ++l) {
    const std::string p = path + ".block" + std::to_string(l) + "_", ls = std::to_string(l);
    W.line(1, "# block " + ls);
    W.line(1, "qkv = " + linear(W, layer_norm(W, "x", p + "ln1", w, o.ln_eps), p + "qkv") + ".chunk(3, -1)");
    W.line(1, "q = qkv[0].view([B, L, " + hs + ", " + hds + "]).transpose(1, 2)");
    W.line(1, "k = torch.cat([past_k[" + ls + "], qkv[1].view([B, L, " + hs + ", " + hds + "]).transpose(1, 2)], 2)");
    W.line(1, "v = torch.cat([past_v[" + ls + "], qkv[2].view([B, L, " + hs + ", " + hds + "]).transpose(1, 2)], 2)");
    W.line(1, "keys.append(k)");
    W.line(1, "values.append(v)");
    W.line(1, "scores = torch.matmul(q, k.transpose(2, 3)).mul(" + num(scale) + ").masked_fill(hidden_key, " +
                  num(std::numeric_limits<float>::lowest()) + ").masked_fill(future, float(\"-inf\"))");
    W.line(1, "y = torch.matmul(torch.softmax(scores, -1), v).transpose(1, 2).reshape([B, L, " + ws + "])");
    W.line(1, "x = x + " + linear(W, "y", p + "attn_proj"));
    W.line(1, "x = x + " + linear(W, "torch.relu(" + linear(W, layer_norm(W, "x", p + "ln2", w, o.ln_eps), p + "fc1") + ")",
                                  p + "fc2"));
  }
  W.line(1, "return " + layer_norm(W, "x", path + ".ln_f", w, o.ln_eps) + ", keys, values");
  W.blank();
}

}  // namespace cec::baselines::rc
