// `cec checkpoint info PATH...`: step and parameter checksum of training checkpoints, to compare
// runs without the policy config (a resumed run against an uninterrupted one, replicas, machines).
#include <cinttypes>
#include <cstdio>
#include <filesystem>

#include "cec/baselines/baseline_trainer.h"
#include "cec/cli/command.h"
#include "cec/core/error.h"
#include "cec/core/json.h"
#include "cec/train/checkpoint.h"

namespace {

int run_info(const std::vector<std::string>& argv) {
  const cec::core::Args args(argv);
  args.allow_only({});
  if (args.positionals().empty())
    cec::fail_input("command line", "PATH", "a checkpoint file or a run folder", "nothing");
  for (const auto& given : args.positionals()) {
    std::string path = given;
    if (std::filesystem::is_directory(given)) {
      const auto latest = cec::train::latest_checkpoint(given + "/checkpoints");
      if (!latest) cec::fail_input(given, "checkpoints/", "at least one checkpoint", "none");
      path = *latest;
    }
    // A CEC checkpoint, or a registered method's (its line names the method).
    cec::core::JsonLine line;
    line.add("path", path);
    // Read once: the bytes tell which kind of checkpoint they hold.
    const std::string bytes = cec::train::read_checkpoint_bytes(path);
    cec::train::CheckpointDigest d;
    if (const auto b = cec::baselines::digest_baseline_archive(bytes, path)) {
      line.add("method", b->method);
      d = b->digest;
    } else {
      d = cec::train::digest_checkpoint_bytes(bytes, path);
    }
    char hex[32];
    std::snprintf(hex, sizeof hex, "%016" PRIx64, d.checksum);
    line.add("step", d.step)
        .add("parameter_tensors", d.tensors)
        .add("parameter_values", d.values)
        .add("checksum", std::string(hex));
    std::printf("%s\n", line.str().c_str());
  }
  return 0;
}

}  // namespace

CEC_COMMAND("checkpoint info", "step and parameter checksum of training checkpoints (one JSON line each)",
            "cec checkpoint info PATH...\n"
            "  PATH   a checkpoint file (runs/<name>/checkpoints/step_<N>.pt) or a run folder (its newest)\n"
            "Prints path, step, parameter tensor and value counts and the FNV-1a 64 checksum of the\n"
            "parameters' bytes: equal checksums mean bitwise-equal weights (cec train checkpoints).\n"
            "A baseline's checkpoint (DT, AT, BC-RNN, BCQ, CQL, any registered method) also names its\n"
            "method; its tensors are every parameter and buffer the method saved, in name order.",
            run_info);
