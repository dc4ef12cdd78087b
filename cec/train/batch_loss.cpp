// Chunked masked NLL over a batch of curricular sequences.
#include "cec/train/batch_loss.h"

#include "cec/core/error.h"

namespace cec::train {

std::string sources_text(const data::Batch& batch) {
  std::string s;
  for (size_t i = 0; i < batch.sources.size(); ++i)
    s += (i ? "; " : "") + std::string("[") + std::to_string(i) + "] " + batch.sources[i];
  return s.empty() ? "(no sources recorded)" : s;
}

void check_batch(const data::Batch& batch) {
  auto fail = [&](const std::string& what) {
    throw Error("malformed batch (" + what + ") from sources: " + sources_text(batch));
  };
  if (!batch.mask.defined() || batch.mask.dim() != 2 || batch.mask.scalar_type() != torch::kBool)
    fail("mask must be [B, S] bool");
  const auto B = batch.mask.size(0), S = batch.mask.size(1);
  auto lead = [&](const torch::Tensor& t) { return t.defined() && t.dim() >= 2 && t.size(0) == B && t.size(1) == S; };
  if (batch.chunk_len <= 0 || S % batch.chunk_len != 0 || S == 0)
    fail("steps " + std::to_string(S) + " are not a whole number of chunks of " + std::to_string(batch.chunk_len));
  if (!lead(batch.first) || batch.first.dim() != 2 || batch.first.scalar_type() != torch::kBool)
    fail("first must be [B, S] bool");
  if (!lead(batch.episode) || batch.episode.dim() != 2) fail("episode must be [B, S]");
  if (!lead(batch.actions)) fail("actions must be [B, S, ...]");
  if (!lead(batch.prev_actions) || batch.prev_actions.sizes() != batch.actions.sizes())
    fail("prev_actions must have the shape of actions");
  for (const auto& [key, t] : batch.obs)
    if (!lead(t)) fail("observation '" + key + "' must be [B, S, ...]");
  if (!batch.sources.empty() && static_cast<int64_t>(batch.sources.size()) != B)
    fail(std::to_string(batch.sources.size()) + " sources for " + std::to_string(B) + " sequences");
}

std::pair<torch::Tensor, torch::Tensor> isolate_episodes(const data::Batch& batch) {
  const auto S = batch.episode.size(1);
  auto start_bs = torch::zeros_like(batch.first);
  if (S > 1) {
    const auto cur = batch.episode.slice(1, 1), before = batch.episode.slice(1, 0, S - 1);
    start_bs.slice(1, 1).copy_(cur.ne(before).logical_and(batch.mask.slice(1, 1)));
  }
  const auto first_bs = batch.first.logical_or(start_bs);
  auto prev = batch.prev_actions.clone();
  if (prev.dim() == 2) {
    prev.masked_fill_(start_bs, -1);
  } else {
    auto start = start_bs;
    while (start.dim() < prev.dim()) start = start.unsqueeze(-1);
    prev.masked_fill_(start.expand_as(prev), 0);
  }
  return {first_bs, prev};
}

void EpisodeNll::add(int64_t episode, double nll_sum, double n) {
  if (episode < 0) return;
  if (static_cast<size_t>(episode) >= nll.size()) {
    nll.resize(static_cast<size_t>(episode) + 1, 0.0);
    steps.resize(static_cast<size_t>(episode) + 1, 0.0);
  }
  nll[static_cast<size_t>(episode)] += nll_sum;
  steps[static_cast<size_t>(episode)] += n;
}

double EpisodeNll::mean(size_t e) const {
  return e < steps.size() && steps[e] > 0 ? nll[e] / steps[e] : std::numeric_limits<double>::quiet_NaN();
}

HeldOutLoss held_out_loss(models::CecPolicyImpl& policy, int64_t count, const std::function<data::Batch(int64_t)>& batch,
                          bool cross_episodic, torch::Device device) {
  torch::NoGradGuard no_grad;
  const bool was_training = policy.is_training();
  policy.eval();
  HeldOutLoss out;
  double nll_sum = 0;
  for (int64_t i = 0; i < count; ++i) {
    const BatchLoss bl = batch_loss(policy, batch(i), cross_episodic, device, nullptr, &out.by_episode);
    nll_sum += bl.loss.item<double>() * static_cast<double>(bl.valid_steps);
    out.valid_steps += bl.valid_steps;
  }
  policy.train(was_training);
  if (out.valid_steps > 0) out.nll = nll_sum / static_cast<double>(out.valid_steps);
  return out;
}

BatchLoss batch_loss(models::CecPolicyImpl& policy, const data::Batch& batch, bool cross_episodic,
                     torch::Device device, core::Rng* rng, EpisodeNll* by_episode) {
  check_batch(batch);
  torch::Tensor first_bs = batch.first, prev_bs = batch.prev_actions;
  if (!cross_episodic) std::tie(first_bs, prev_bs) = isolate_episodes(batch);

  const int64_t L = batch.chunk_len, K = batch.num_chunks();
  BatchLoss out;
  out.valid_steps = batch.mask.sum().item<int64_t>();
  if (out.valid_steps == 0) throw Error("batch has no valid step; sources: " + sources_text(batch));

  models::PolicyState state = policy.initial_state(batch.batch_size(), device);
  torch::Tensor nll_sum = torch::zeros({}, torch::TensorOptions().device(device));
  for (int64_t k = 0; k < K; ++k) {
    auto chunk = [&](const torch::Tensor& t) { return t.slice(1, k * L, (k + 1) * L).to(device); };
    models::ObsMap obs;
    for (const auto& [key, t] : batch.obs) obs[key] = chunk(t);
    const auto mask = chunk(batch.mask);
    auto out_k = policy.forward(obs, chunk(prev_bs), chunk(first_bs), state, rng);
    state = std::move(out_k.state);
    const auto actions = chunk(batch.actions);
    nll_sum = nll_sum + policy.nll_sum(out_k.params, actions, mask);
    if (by_episode) {
      torch::NoGradGuard no_grad;
      const auto episode = chunk(batch.episode);
      const int64_t last = episode.max().item<int64_t>();
      for (int64_t e = 0; e <= last; ++e) {
        const auto m = mask & episode.eq(e);
        const double n = static_cast<double>(m.sum().item<int64_t>());
        if (n > 0) by_episode->add(e, policy.nll_sum(out_k.params, actions, m).item<double>(), n);
      }
    }
  }
  out.loss = nll_sum / static_cast<double>(out.valid_steps);
  return out;
}

}  // namespace cec::train
