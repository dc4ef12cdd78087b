// The TorchScript twins of the RoboMimic baselines' evaluation policies (for
// cec/baselines/baseline_export.h): the observation encoder and ObsMlp of obs_encoder.h
// (obs_encoder_script.cpp), and the exported BC-RNN (bc_rnn_script.cpp), BCQ (bcq_script.cpp) and
// CQL (cql_script.cpp) steps.
#pragma once
#include <string>
#include <vector>

#include "cec/baselines/baseline_script.h"
#include "cec/baselines/robomimic/bc_rnn.h"
#include "cec/baselines/robomimic/bcq.h"
#include "cec/baselines/robomimic/cql.h"

namespace cec::baselines::robomimic {

// Emits the camera encoders of the RoboObsEncoder at `path` (e.g. "q1.encoder") as methods and
// `def <name>(self, obs: Dict[str, Tensor]) -> Tensor`: RoboObsEncoder::forward in eval mode,
// obs [B, ...] -> [B, out_dim] (cameras by sorted key, then the low-dim keys sorted, float32).
void obs_encoder_methods(exporting::script::Writer& W, const std::string& name, const std::string& path,
                         const RoboObsEncoderOptions& options);
// Lines `out = ...` of the ObsMlp at `path`'s layers (path + ".linear<i>", ReLU between) on the
// input expression `in` (its features, with the extra input concatenated).
void obs_mlp_lines(exporting::script::Writer& W, int indent, const std::string& out, const std::string& in,
                   const std::string& path);

// initial_state() of a stateless method (BCQ, CQL): an empty dictionary that forward() returns.
void stateless_methods(exporting::script::Writer& W);

// The exports of the trained networks. BC-RNN: the most likely mode's mean (the native
// evaluation with gmm_eval: mode); CQL: tanh(mean); BCQ: the best of eval_samples VAE proposals
// under Q_1, the prior latents an input of forward_noise() (forward() draws them with torch.randn).
BaselineScript bc_rnn_script(const BcRnn& bc_rnn);
BaselineScript bcq_script(Bcq& bcq);
BaselineScript cql_script(const Cql& cql);

}  // namespace cec::baselines::robomimic
