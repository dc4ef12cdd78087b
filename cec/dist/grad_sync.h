// Gradient all-reduce in buckets, overlapped with the backward pass: each parameter's gradient is
// copied into its bucket's flat buffer by an autograd hook the moment it is computed, and a bucket
// whose gradients are all in is reduced asynchronously (Gloo's worker thread) while backward goes
// on. Buckets are launched strictly in bucket order on every rank, so the collectives always match
// even where gradients arrive in another order. finish() waits and writes the summed gradients
// into the parameters' .grad.
#pragma once
#include <torch/torch.h>

#include <memory>
#include <mutex>
#include <vector>

#include "cec/dist/group.h"

namespace cec::dist {

class GradientSync {
 public:
  // params: every trainable parameter, the same list in the same order on every rank. Buckets hold
  // up to bucket_bytes of gradients (parameters in reverse order: roughly the order backward
  // produces them). Registers one hook per parameter (kept for the object's lifetime).
  GradientSync(std::shared_ptr<Group> group, std::vector<torch::Tensor> params, int64_t bucket_bytes);

  // Before each backward: clears the buckets. Until finish(), hooks collect gradients.
  void prepare();
  // After backward: launches the buckets not yet launched (parameters without a gradient count as
  // zeros), waits for all, and sets every parameter's .grad to the sum over ranks.
  void finish();

  int64_t buckets() const { return static_cast<int64_t>(buckets_.size()); }
  // Seconds finish() spent waiting for all-reduces in the last step (the part not overlapped).
  double last_wait_s() const { return last_wait_s_; }

 private:
  struct Bucket {
    std::vector<size_t> params;  // indices into params_
    torch::Tensor flat;          // float32 [numel of all]
    int64_t pending = 0;
    c10::intrusive_ptr<c10d::Work> work;
  };
  void on_grad(size_t param, const torch::Tensor& grad);
  void launch_ready();  // with mu_ held

  std::shared_ptr<Group> group_;
  std::vector<torch::Tensor> params_;
  std::vector<size_t> bucket_of_;   // param -> bucket
  std::vector<int64_t> offset_of_;  // param -> offset in its bucket's flat buffer
  std::vector<char> seen_;          // param got its gradient this step
  std::vector<Bucket> buckets_;
  size_t next_launch_ = 0;
  bool collecting_ = false;
  double last_wait_s_ = 0;
  std::mutex mu_;
};

}  // namespace cec::dist
