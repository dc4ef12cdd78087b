// `cec launch --nproc N [...] -- CMD...`: runs CMD as the N local ranks of a data-parallel job.
#include "cec/cli/command.h"
#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/dist/launch.h"

namespace {

const char* kLaunchHelp =
    "cec launch --nproc N [--nnodes M --node-rank R] [--master-addr HOST] [--master-port PORT] [--grace S] -- CMD...\n"
    "\n"
    "Starts N processes running CMD with WORLD_SIZE, RANK, LOCAL_RANK, LOCAL_WORLD_SIZE, MASTER_ADDR\n"
    "and MASTER_PORT set (the variables torchrun and Slurm wrappers set), so that `cec train` and\n"
    "`cec eval` run as the ranks of one data-parallel job (docs/distributed.md). CMD's first word\n"
    "`cec` means this binary. Each rank gets CEC_THREADS = cores / N unless CEC_THREADS is set.\n"
    "  --nproc N          ranks on this machine\n"
    "  --nnodes M         machines of the job (default 1); run the same command on each with its\n"
    "  --node-rank R      index (0 .. M-1); ranks are R*N .. R*N+N-1\n"
    "  --master-addr HOST rank 0's machine (default 127.0.0.1)\n"
    "  --master-port PORT its rendezvous port (default: a free port; required with --nnodes > 1)\n"
    "  --grace S          seconds between SIGTERM and SIGKILL when stopping the ranks (default 10)\n"
    "SIGINT/SIGTERM/SIGHUP are forwarded to every rank. The first rank that fails stops the others;\n"
    "the exit status is 0 when all succeed, else that rank's (128 + signal when killed).\n"
    "CEC_DIST_TIMEOUT_S (default 300) bounds how long a rank waits for the others.";

int run_launch(const std::vector<std::string>& argv) {
  // Everything after "--" (or after the flags) is the command, passed through untouched.
  std::vector<std::string> flags, command;
  size_t i = 0;
  for (; i < argv.size(); ++i) {
    if (argv[i] == "--") {
      ++i;
      break;
    }
    if (argv[i].rfind("--", 0) != 0) break;
    flags.push_back(argv[i]);
    if (argv[i].find('=') == std::string::npos && i + 1 < argv.size()) flags.push_back(argv[++i]);
  }
  command.assign(argv.begin() + static_cast<long>(i), argv.end());
  const cec::core::Args args(flags, {});
  args.allow_only({"--nproc", "--nnodes", "--node-rank", "--master-addr", "--master-port", "--grace"});
  if (!args.has("--nproc")) cec::fail_input("command line", "--nproc", "the number of ranks to start", "nothing");
  cec::dist::LaunchOptions o;
  o.nproc = static_cast<int>(args.get_int("--nproc", 1));
  o.nnodes = static_cast<int>(args.get_int("--nnodes", 1));
  o.node_rank = static_cast<int>(args.get_int("--node-rank", 0));
  o.master_port = static_cast<int>(args.get_int("--master-port", 0));
  o.master_addr = args.get("--master-addr", o.master_addr);
  o.grace_s = args.get_double("--grace", o.grace_s);
  return cec::dist::launch_local(o, command);
}

}  // namespace

CEC_COMMAND("launch", "run a command as the N local ranks of a data-parallel job", kLaunchHelp, run_launch);
