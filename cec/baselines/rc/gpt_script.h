// The TorchScript twin of gpt.h (for the exported DT / AT policies, cec/baselines/baseline_export.h):
// the same GPT-2 blocks over already-embedded tokens, with the KV cache as explicit tensors.
#pragma once
#include <string>

#include "cec/baselines/rc/gpt.h"
#include "cec/export/script_writer.h"

namespace cec::baselines::rc {

// Emits `def <name>(self, x: Tensor, key_mask: Tensor, past_k: List[Tensor], past_v: List[Tensor])
// -> Tuple[Tensor, List[Tensor], List[Tensor]]`, Gpt::forward in eval mode (no dropout) with the
// weights of the Gpt at `path` (e.g. "gpt"): x [B, L, width] new tokens, key_mask [B, P + L] bool
// (true = a real token; the P cached ones first), past_k / past_v per layer [B, heads, P,
// width / heads]; returns the hidden states [B, L, width] after the final LayerNorm and the keys /
// values of the P + L tokens. Masking as Gpt::forward: a masked key gets the lowest finite score,
// a future one -inf.
void gpt_method(exporting::script::Writer& W, const std::string& name, const std::string& path, const GptOptions& o);

}  // namespace cec::baselines::rc
