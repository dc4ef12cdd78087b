// Local launcher of the ranks of a data-parallel job.
#include "cec/dist/launch.h"

#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "cec/core/error.h"

namespace cec::dist {

namespace {
std::atomic<int> g_signal{0};
void on_signal(int sig) { g_signal.store(sig); }

std::string self_exe() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw Error("cec launch: cannot find this binary (/proc/self/exe)");
  return std::string(buf, static_cast<size_t>(n));
}

int exit_code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}
}  // namespace

int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw Error("cec launch: cannot open a socket to find a free port: " + std::string(std::strerror(errno)));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    ::close(fd);
    throw Error("cec launch: cannot bind a socket to find a free port: " + std::string(std::strerror(errno)));
  }
  const int port = ntohs(addr.sin_port);
  ::close(fd);
  return port;
}

void validate(LaunchOptions& o) {
  const std::string where = "command line";
  if (o.nproc < 1 || o.nproc > 256) fail_input(where, "--nproc", "an integer in [1, 256]", std::to_string(o.nproc));
  if (o.nnodes < 1) fail_input(where, "--nnodes", "an integer >= 1", std::to_string(o.nnodes));
  if (o.node_rank < 0 || o.node_rank >= o.nnodes)
    fail_input(where, "--node-rank", "an integer in [0, --nnodes)", std::to_string(o.node_rank));
  if (o.master_port < 0 || o.master_port > 65535)
    fail_input(where, "--master-port", "a port in [1, 65535] (0: pick a free one)", std::to_string(o.master_port));
  if (o.master_port == 0) {
    if (o.nnodes > 1)
      fail_input(where, "--master-port", "the same port on every machine of a multi-machine job", "none");
    o.master_port = free_port();
  }
  if (!(o.grace_s >= 0)) fail_input(where, "--grace", "seconds >= 0", std::to_string(o.grace_s));
}

int launch_local(LaunchOptions o, const std::vector<std::string>& command) {
  if (command.empty()) fail_input("command line", "CMD", "a command to run on every rank", "nothing");
  validate(o);
  const std::string exe = command[0] == "cec" ? self_exe() : command[0];
  const int world = o.nproc * o.nnodes;

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {}, old_term {}, old_hup {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  sigaction(SIGHUP, &sa, &old_hup);

  std::vector<pid_t> pids;
  for (int i = 0; i < o.nproc; ++i) {
    const int rank = o.node_rank * o.nproc + i;
    const pid_t pid = ::fork();
    if (pid < 0) {
      for (pid_t p : pids) ::kill(p, SIGKILL);
      throw Error("cec launch: fork failed: " + std::string(std::strerror(errno)));
    }
    if (pid == 0) {
      sigaction(SIGINT, &old_int, nullptr);
      sigaction(SIGTERM, &old_term, nullptr);
      sigaction(SIGHUP, &old_hup, nullptr);
      ::setenv("WORLD_SIZE", std::to_string(world).c_str(), 1);
      ::setenv("RANK", std::to_string(rank).c_str(), 1);
      ::setenv("LOCAL_RANK", std::to_string(i).c_str(), 1);
      ::setenv("LOCAL_WORLD_SIZE", std::to_string(o.nproc).c_str(), 1);
      ::setenv("MASTER_ADDR", o.master_addr.c_str(), 1);
      ::setenv("MASTER_PORT", std::to_string(o.master_port).c_str(), 1);
      // Unless told, the ranks share this machine's cores (torchrun sets OMP_NUM_THREADS=1 alike).
      if (!std::getenv("CEC_THREADS")) {
        const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
        ::setenv("CEC_THREADS", std::to_string(std::max(1u, cores / static_cast<unsigned>(o.nproc))).c_str(), 1);
      }
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(exe.c_str()));
      for (size_t k = 1; k < command.size(); ++k) argv.push_back(const_cast<char*>(command[k].c_str()));
      argv.push_back(nullptr);
      ::execvp(exe.c_str(), argv.data());
      std::fprintf(stderr, "cec launch: rank %d: cannot run '%s': %s\n", rank, exe.c_str(), std::strerror(errno));
      ::_exit(127);
    }
    pids.push_back(pid);
  }

  // Wait for every child; the first failure (or a signal to us) stops the rest.
  std::vector<bool> done(pids.size(), false);
  int remaining = static_cast<int>(pids.size());
  int result = 0;
  bool stopping = false;
  std::chrono::steady_clock::time_point stop_at;
  auto stop_others = [&](int sig) {
    for (size_t k = 0; k < pids.size(); ++k)
      if (!done[k]) ::kill(pids[k], sig);
  };
  while (remaining > 0) {
    if (const int sig = g_signal.exchange(0)) {
      stop_others(sig);  // forwarded: each rank handles it as if run alone
      if (result == 0) result = 128 + sig;
      if (!stopping) {
        stopping = true;
        stop_at = std::chrono::steady_clock::now();
      }
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      for (size_t k = 0; k < pids.size(); ++k) {
        if (pids[k] != pid || done[k]) continue;
        done[k] = true;
        --remaining;
        const int code = exit_code_of(status);
        if (code != 0 && result == 0) {
          result = code;
          std::fprintf(stderr, "cec launch: rank %d exited with status %d; stopping the other ranks\n",
                       o.node_rank * o.nproc + static_cast<int>(k), code);
          stop_others(SIGTERM);
          stopping = true;
          stop_at = std::chrono::steady_clock::now();
        }
      }
      continue;
    }
    if (stopping && std::chrono::duration<double>(std::chrono::steady_clock::now() - stop_at).count() > o.grace_s) {
      stop_others(SIGKILL);
      stop_at = std::chrono::steady_clock::now() + std::chrono::hours(1);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  sigaction(SIGHUP, &old_hup, nullptr);
  return result;
}

}  // namespace cec::dist
