// One process's membership of a data-parallel job: a c10d TCPStore rendezvous at MASTER_ADDR:
// MASTER_PORT (rank 0 serves it) and a Gloo process group, LibTorch's own torch.distributed engine.
// Every failure of a collective (a lost rank, a timeout) becomes a cec::Error that names this rank
// and the operation, so a job stops with a message instead of hanging.
#pragma once
#include <torch/csrc/distributed/c10d/Store.hpp>
#include <torch/csrc/distributed/c10d/Work.hpp>
#include <torch/torch.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cec/dist/dist_env.h"

namespace c10d {
class ProcessGroupGloo;
}  // namespace c10d

namespace cec::dist {

class Group {
 public:
  // Rendezvous with the other world_size - 1 ranks; throws cec::Error naming MASTER_ADDR:PORT when
  // they do not all arrive within env.timeout_s.
  explicit Group(const DistEnv& env);
  ~Group();
  Group(const Group&) = delete;
  Group& operator=(const Group&) = delete;

  int rank() const { return env_.rank; }
  int world_size() const { return env_.world_size; }
  bool is_lead() const { return env_.rank == 0; }
  const DistEnv& env() const { return env_; }
  // "rank 1 of 2"
  std::string name() const;

  // In-place sum over ranks (Gloo's ring all-reduce: every rank gets the same bytes).
  void all_reduce_sum(torch::Tensor& t, const std::string& what);
  // Asynchronous all-reduce (sum); finish with wait().
  c10::intrusive_ptr<c10d::Work> all_reduce_sum_async(torch::Tensor& t);
  void wait(const c10::intrusive_ptr<c10d::Work>& work, const std::string& what);
  // In-place: every rank gets root's tensor (same shape and dtype on every rank).
  void broadcast(torch::Tensor& t, int root, const std::string& what);
  // Every rank gets root's bytes.
  std::string broadcast_bytes(const std::string& bytes, int root, const std::string& what);
  // Every rank gets every rank's bytes, in rank order.
  std::vector<std::string> all_gather_bytes(const std::string& bytes, const std::string& what);
  void barrier(const std::string& what);

 private:
  [[noreturn]] void fail(const std::string& what, const std::string& why) const;
  // Starts a collective and waits for it, turning either failure into fail(what, ...).
  void run(const std::string& what, const std::function<c10::intrusive_ptr<c10d::Work>()>& start);
  DistEnv env_;
  c10::intrusive_ptr<c10d::Store> store_;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> pg_;
};

// The job of this process: built once from the environment on first use (rendezvous), null when
// WORLD_SIZE is unset or 1. Shared by `cec train` and `cec eval`.
std::shared_ptr<Group> world();

// FNV-1a 64 of the bytes of every tensor (in order): a checksum of parameters that differs when a
// single bit does.
uint64_t checksum(const std::vector<torch::Tensor>& tensors);

// Throws cec::Error naming every rank whose `value` differs from rank 0's ("rank 1's parameters
// differ from rank 0's after step 200 ..."). `what` names the value, `when` the moment.
void check_same_on_all_ranks(Group& group, uint64_t value, const std::string& what, const std::string& when);

// [begin, end) of the `count` items (sequences of a batch, runs of an evaluation) that rank `rank`
// of `world` takes: contiguous blocks, the first count % world ranks one longer.
std::pair<int64_t, int64_t> shard_range(int64_t count, int rank, int world);

}  // namespace cec::dist
