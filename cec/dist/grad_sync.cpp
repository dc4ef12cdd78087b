// Bucketed, overlapped gradient all-reduce.
#include "cec/dist/grad_sync.h"

#include <torch/csrc/distributed/c10d/Work.hpp>

#include <chrono>

#include "cec/core/error.h"

namespace cec::dist {

GradientSync::GradientSync(std::shared_ptr<Group> group, std::vector<torch::Tensor> params, int64_t bucket_bytes)
    : group_(std::move(group)), params_(std::move(params)) {
  check(group_ != nullptr, "GradientSync needs a process group");
  bucket_of_.resize(params_.size());
  offset_of_.resize(params_.size());
  seen_.assign(params_.size(), 0);
  std::vector<int64_t> sizes;
  int64_t filled = 0;
  for (size_t k = params_.size(); k-- > 0;) {
    const auto& p = params_[k];
    check(p.scalar_type() == torch::kFloat32, "GradientSync: parameters must be float32");
    const int64_t bytes = p.numel() * 4;
    if (buckets_.empty() || (filled > 0 && filled + bytes > bucket_bytes)) {
      buckets_.emplace_back();
      sizes.push_back(0);
      filled = 0;
    }
    bucket_of_[k] = buckets_.size() - 1;
    offset_of_[k] = sizes.back();
    buckets_.back().params.push_back(k);
    sizes.back() += p.numel();
    filled += bytes;
  }
  for (size_t b = 0; b < buckets_.size(); ++b) buckets_[b].flat = torch::zeros({sizes[b]}, torch::kFloat32);
  for (size_t k = 0; k < params_.size(); ++k) {
    params_[k].register_hook([this, k](torch::Tensor grad) { on_grad(k, grad); });
  }
}

void GradientSync::prepare() {
  std::lock_guard<std::mutex> lock(mu_);
  for (auto& b : buckets_) {
    b.flat.zero_();
    b.pending = static_cast<int64_t>(b.params.size());
    b.work.reset();
  }
  std::fill(seen_.begin(), seen_.end(), 0);
  next_launch_ = 0;
  collecting_ = true;
}

void GradientSync::on_grad(size_t k, const torch::Tensor& grad) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!collecting_) return;  // a backward outside prepare()/finish() (validation never has one)
  Bucket& b = buckets_[bucket_of_[k]];
  b.flat.narrow(0, offset_of_[k], params_[k].numel()).add_(grad.detach().reshape({-1}));
  if (!seen_[k]) {
    seen_[k] = 1;
    b.pending -= 1;
  }
  launch_ready();
}

void GradientSync::launch_ready() {
  while (next_launch_ < buckets_.size() && buckets_[next_launch_].pending == 0) {
    Bucket& b = buckets_[next_launch_++];
    b.work = group_->all_reduce_sum_async(b.flat);
  }
}

void GradientSync::finish() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    collecting_ = false;
    for (auto& b : buckets_) b.pending = 0;  // parameters without a gradient contribute zeros
    launch_ready();
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < buckets_.size(); ++i)
    group_->wait(buckets_[i].work, "the gradient all-reduce (bucket " + std::to_string(i) + ")");
  last_wait_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  torch::NoGradGuard no_grad;
  for (size_t k = 0; k < params_.size(); ++k) {
    const auto sum = buckets_[bucket_of_[k]].flat.narrow(0, offset_of_[k], params_[k].numel()).view_as(params_[k]);
    auto& g = params_[k].mutable_grad();
    if (g.defined()) g.copy_(sum);
    else g = sum.clone();
  }
}

}  // namespace cec::dist
