// The data-parallel job a process belongs to, read from the variables torchrun, Slurm wrappers and
// `cec launch` set: WORLD_SIZE, RANK, LOCAL_RANK, MASTER_ADDR, MASTER_PORT (docs/distributed.md).
#pragma once
#include <functional>
#include <optional>
#include <string>

namespace cec::dist {

struct DistEnv {
  int rank = 0;
  int world_size = 1;
  int local_rank = 0;
  std::string master_addr = "127.0.0.1";
  int master_port = 29500;
  // Seconds a collective or the rendezvous may wait for the other ranks (CEC_DIST_TIMEOUT_S).
  double timeout_s = 300;
  // Network interface Gloo binds to (GLOO_SOCKET_IFNAME, as in PyTorch); empty: the address
  // MASTER_ADDR is reached through, which is loopback on one machine.
  std::string socket_ifname;
};

// Reads the job from `getenv` (the process environment by default). nullopt when WORLD_SIZE is
// unset: a plain single-process run. Malformed or inconsistent values (RANK >= WORLD_SIZE, a port
// outside 1..65535, ...) throw cec::InputError naming the variable, the expected and the found value.
std::optional<DistEnv> env_from(const std::function<const char*(const char*)>& getenv);
std::optional<DistEnv> env_from_process();

}  // namespace cec::dist
