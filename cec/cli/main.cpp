// Entry point of the `cec` binary: dispatches to the registered subcommands and turns exceptions
// into one clear error line and a non-zero exit code.
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "cec/cli/command.h"
#include "cec/core/error.h"
#include "cec/core/runtime.h"

namespace cec::cli {

std::map<std::string, Command>& registry() {
  static std::map<std::string, Command> commands;
  return commands;
}

Registrar::Registrar(std::string name, std::string summary, std::string help,
                     std::function<int(const std::vector<std::string>&)> run) {
  registry()[name] = Command{name, std::move(summary), std::move(help), std::move(run)};
}

namespace {
void print_usage() {
  std::printf("usage: cec <command> [args] [key.sub=value ...]\n\ncommands:\n");
  for (const auto& [name, cmd] : registry()) std::printf("  %-22s %s\n", name.c_str(), cmd.summary.c_str());
  std::printf("\n`cec <command> --help` documents each command's flags.\n");
}
}  // namespace

}  // namespace cec::cli

int main(int argc, char** argv) {
  using namespace cec::cli;
  cec::core::use_passive_openmp(argv);
  // Past a file-size limit (`ulimit -f`) a write then fails with EFBIG, reported with the file's
  // name, instead of the signal killing the process mid-file.
  std::signal(SIGXFSZ, SIG_IGN);
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage();
    return args.empty() ? 2 : 0;
  }
  // Longest registered name that prefixes the arguments.
  const Command* found = nullptr;
  size_t words = 0;
  for (const auto& [name, cmd] : registry()) {
    std::vector<std::string> parts;
    size_t start = 0;
    for (size_t pos; (pos = name.find(' ', start)) != std::string::npos; start = pos + 1)
      parts.push_back(name.substr(start, pos - start));
    parts.push_back(name.substr(start));
    if (parts.size() > args.size() || parts.size() <= words) continue;
    if (std::equal(parts.begin(), parts.end(), args.begin())) {
      found = &cmd;
      words = parts.size();
    }
  }
  if (!found) {
    std::fprintf(stderr, "cec: unknown command '%s'\n\n", args[0].c_str());
    print_usage();
    return 2;
  }
  std::vector<std::string> rest(args.begin() + words, args.end());
  for (const auto& a : rest) {
    if (a == "--help" || a == "-h") {
      std::printf("usage: cec %s\n\n%s\n", found->name.c_str(), found->help.c_str());
      return 0;
    }
  }
  const char* threads = std::getenv("CEC_THREADS");
  cec::core::init_runtime(threads ? std::atoi(threads) : 0);
  try {
    return found->run(rest);
  } catch (const cec::InputError& e) {
    std::fprintf(stderr, "cec %s: error: %s\n", found->name.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cec %s: error: %s\n", found->name.c_str(), e.what());
    return 1;
  }
}
