// Subcommand registry of the `cec` binary. Each cec/cli/cmd_*.cpp registers its commands with
// CEC_COMMAND; the name may have several words ("bench txl"), matched longest first.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cec/core/args.h"

namespace cec::cli {

struct Command {
  std::string name, summary, help;  // help: full usage text shown by --help
  std::function<int(const std::vector<std::string>& args)> run;
};

std::map<std::string, Command>& registry();

struct Registrar {
  Registrar(std::string name, std::string summary, std::string help,
            std::function<int(const std::vector<std::string>&)> run);
};

}  // namespace cec::cli

#define CEC_CLI_CONCAT2(a, b) a##b
#define CEC_CLI_CONCAT(a, b) CEC_CLI_CONCAT2(a, b)
// CEC_COMMAND("bench txl", "one-line summary", "usage text", [](const std::vector<std::string>& a) {...});
#define CEC_COMMAND(name, summary, help, fn) \
  static ::cec::cli::Registrar CEC_CLI_CONCAT(cec_cmd_registrar_, __COUNTER__)(name, summary, help, fn)
