// The Gloo process group over a TCPStore rendezvous.
#include "cec/dist/group.h"

// ProcessGroupGloo.hpp declares its class only under this macro (Debian's LibTorch is built with it).
#ifndef USE_C10D_GLOO
#define USE_C10D_GLOO
#endif

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include <cstring>
#include <mutex>

#include "cec/core/error.h"

namespace cec::dist {

namespace {
// LibTorch's errors carry a C++ backtrace in what(); the message alone is what a user needs.
std::string message_of(const std::exception& e) {
  if (const auto* c = dynamic_cast<const c10::Error*>(&e)) return c->what_without_backtrace();
  return e.what();
}

std::chrono::milliseconds to_ms(double s) { return std::chrono::milliseconds(static_cast<int64_t>(s * 1000.0)); }
}  // namespace

std::string Group::name() const {
  return "rank " + std::to_string(env_.rank) + " of " + std::to_string(env_.world_size);
}

void Group::fail(const std::string& what, const std::string& why) const {
  throw Error(name() + ": " + what + " failed: " + why +
              " (another rank stopped, was killed or is slower than CEC_DIST_TIMEOUT_S = " +
              std::to_string(static_cast<int64_t>(env_.timeout_s)) + " s; see its log)");
}

Group::Group(const DistEnv& env) : env_(env) {
  const std::string at = env_.master_addr + ":" + std::to_string(env_.master_port);
  try {
    c10d::TCPStoreOptions so;
    so.port = static_cast<uint16_t>(env_.master_port);
    so.isServer = env_.rank == 0;
    so.numWorkers = static_cast<size_t>(env_.world_size);
    so.waitWorkers = true;
    so.timeout = to_ms(env_.timeout_s);
    store_ = c10::make_intrusive<c10d::TCPStore>(env_.master_addr, so);
  } catch (const std::exception& e) {
    throw Error(name() + ": rendezvous at MASTER_ADDR:MASTER_PORT = " + at + " failed: " + message_of(e) +
                " (are all WORLD_SIZE = " + std::to_string(env_.world_size) +
                " ranks started, and is the port free on rank 0's machine?)");
  }
  try {
    auto options = c10d::ProcessGroupGloo::Options::create(to_ms(env_.timeout_s));
    // One machine (MASTER_ADDR loopback): bind to loopback. Several: the interface named by
    // GLOO_SOCKET_IFNAME, else the address this machine's host name resolves to (Gloo's default).
    const bool loopback = env_.master_addr == "localhost" || env_.master_addr.rfind("127.", 0) == 0;
    options->devices.push_back(!env_.socket_ifname.empty()
                                   ? c10d::ProcessGroupGloo::createDeviceForInterface(env_.socket_ifname)
                               : loopback ? c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1")
                                          : c10d::ProcessGroupGloo::createDefaultDevice());
    options->threads = 1;
    pg_ = c10::make_intrusive<c10d::ProcessGroupGloo>(store_, env_.rank, env_.world_size, options);
  } catch (const std::exception& e) {
    throw Error(name() + ": creating the Gloo process group (MASTER_ADDR:MASTER_PORT = " + at + ") failed: " +
                message_of(e));
  }
}

Group::~Group() = default;

void Group::wait(const c10::intrusive_ptr<c10d::Work>& work, const std::string& what) {
  try {
    work->wait(to_ms(env_.timeout_s));
  } catch (const std::exception& e) {
    fail(what, message_of(e));
  }
}

c10::intrusive_ptr<c10d::Work> Group::all_reduce_sum_async(torch::Tensor& t) {
  std::vector<torch::Tensor> v{t};
  return pg_->allreduce(v);
}

void Group::run(const std::string& what, const std::function<c10::intrusive_ptr<c10d::Work>()>& start) {
  c10::intrusive_ptr<c10d::Work> work;
  try {
    work = start();
  } catch (const std::exception& e) {
    fail(what, message_of(e));
  }
  wait(work, what);
}

void Group::all_reduce_sum(torch::Tensor& t, const std::string& what) {
  run(what, [&] { return all_reduce_sum_async(t); });
}

void Group::broadcast(torch::Tensor& t, int root, const std::string& what) {
  std::vector<torch::Tensor> v{t};
  c10d::BroadcastOptions o;
  o.rootRank = root;
  run(what, [&] { return pg_->broadcast(v, o); });
}

std::string Group::broadcast_bytes(const std::string& bytes, int root, const std::string& what) {
  torch::Tensor size = torch::tensor({static_cast<int64_t>(env_.rank == root ? bytes.size() : 0)}, torch::kInt64);
  broadcast(size, root, what + " (size)");
  const int64_t n = size.item<int64_t>();
  if (n == 0) return {};
  torch::Tensor data = torch::empty({n}, torch::kUInt8);
  if (env_.rank == root) std::memcpy(data.data_ptr(), bytes.data(), static_cast<size_t>(n));
  broadcast(data, root, what);
  return std::string(reinterpret_cast<const char*>(data.data_ptr()), static_cast<size_t>(n));
}

std::vector<std::string> Group::all_gather_bytes(const std::string& bytes, const std::string& what) {
  // Sizes first (an all-reduce of one-hot rows), then every rank's bytes padded to the largest.
  torch::Tensor sizes = torch::zeros({env_.world_size}, torch::kInt64);
  sizes[env_.rank] = static_cast<int64_t>(bytes.size());
  all_reduce_sum(sizes, what + " (sizes)");
  const int64_t max_n = sizes.max().item<int64_t>();
  std::vector<std::string> out(static_cast<size_t>(env_.world_size));
  if (max_n == 0) return out;
  torch::Tensor mine = torch::zeros({max_n}, torch::kUInt8);
  std::memcpy(mine.data_ptr(), bytes.data(), bytes.size());
  std::vector<std::vector<torch::Tensor>> outputs(1);
  for (int r = 0; r < env_.world_size; ++r) outputs[0].push_back(torch::empty({max_n}, torch::kUInt8));
  std::vector<torch::Tensor> inputs{mine};
  run(what, [&] { return pg_->allgather(outputs, inputs); });
  for (int r = 0; r < env_.world_size; ++r)
    out[static_cast<size_t>(r)].assign(reinterpret_cast<const char*>(outputs[0][static_cast<size_t>(r)].data_ptr()),
                                       static_cast<size_t>(sizes[r].item<int64_t>()));
  return out;
}

void Group::barrier(const std::string& what) {
  torch::Tensor t = torch::zeros({1}, torch::kInt64);
  all_reduce_sum(t, what);
}

std::shared_ptr<Group> world() {
  static std::mutex mu;
  static std::shared_ptr<Group> group;
  static bool made = false;
  std::lock_guard<std::mutex> lock(mu);
  if (!made) {
    const auto env = env_from_process();
    if (env && env->world_size > 1) group = std::make_shared<Group>(*env);
    made = true;
  }
  return group;
}

uint64_t checksum(const std::vector<torch::Tensor>& tensors) {
  uint64_t h = 1469598103934665603ull;
  for (const auto& t0 : tensors) {
    const torch::Tensor t = t0.detach().to(torch::kCPU).contiguous();
    const auto* p = static_cast<const unsigned char*>(t.data_ptr());
    const size_t n = static_cast<size_t>(t.numel()) * t.element_size();
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  return h;
}

void check_same_on_all_ranks(Group& group, uint64_t value, const std::string& what, const std::string& when) {
  torch::Tensor all = torch::zeros({group.world_size()}, torch::kInt64);
  int64_t v;
  std::memcpy(&v, &value, sizeof v);
  all[group.rank()] = v;
  group.all_reduce_sum(all, "comparing " + what + " " + when);
  std::string differ;
  const int64_t lead = all[0].item<int64_t>();
  for (int r = 1; r < group.world_size(); ++r)
    if (all[r].item<int64_t>() != lead) differ += (differ.empty() ? "" : ", ") + std::to_string(r);
  if (!differ.empty())
    throw Error(group.name() + ": the " + what + " of rank(s) " + differ + " differ from rank 0's " + when +
                ": the replicas diverged (a different binary, thread count or checkpoint on that rank?)");
}

std::pair<int64_t, int64_t> shard_range(int64_t count, int rank, int world) {
  const int64_t base = count / world, extra = count % world;
  const int64_t begin = rank * base + std::min<int64_t>(rank, extra);
  return {begin, begin + base + (rank < extra ? 1 : 0)};
}

}  // namespace cec::dist
