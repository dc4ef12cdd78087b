// Starting the local ranks of a data-parallel job (`cec launch`, docs/distributed.md): N child
// processes with WORLD_SIZE, RANK, LOCAL_RANK, LOCAL_WORLD_SIZE, MASTER_ADDR and MASTER_PORT set, as
// torchrun sets them, and CEC_THREADS = cores / N unless it is set. SIGINT / SIGTERM / SIGHUP are forwarded to every child; the first child that
// fails makes the others stop (SIGTERM, SIGKILL after a grace period) and its exit status is the
// launcher's.
#pragma once
#include <string>
#include <vector>

namespace cec::dist {

struct LaunchOptions {
  int nproc = 1;       // ranks on this machine
  int nnodes = 1;      // machines of the job
  int node_rank = 0;   // this machine's index (its ranks are node_rank * nproc + 0 .. nproc - 1)
  std::string master_addr = "127.0.0.1";
  int master_port = 0;  // 0: a free port of this machine (one machine only)
  double grace_s = 10;  // SIGTERM -> SIGKILL delay when stopping the other ranks
};

// Checks the options (errors name the flag); picks a free port when master_port is 0.
void validate(LaunchOptions& o);

// Runs `command` (argv; argv[0] looked up in PATH, "cec" meaning this binary) nproc times and
// returns the job's exit code: 0 when every rank exits 0, else the first failure's code (128 +
// signal for a rank killed by a signal).
int launch_local(LaunchOptions options, const std::vector<std::string>& command);

// A TCP port that is free on this machine right now (bound to port 0, then released).
int free_port();

}  // namespace cec::dist
