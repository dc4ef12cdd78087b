// `cec export RUN_OR_CHECKPOINT --out policy.pt`: writes a trained run of any method (CEC, DT, AT,
// BC-RNN, BCQ, CQL or one registered from outside: the run's config.yaml names it) as a TorchScript
// module through its method's export (cec/experiment/methods.h, docs/export.md), which loads the
// file back and checks one step against the native model.
#include <cstdio>

#include "cec/cli/command.h"
#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/experiment/methods.h"
#include "cec/experiment/policy_loading.h"

namespace {

int run_export(const std::vector<std::string>& argv) {
  cec::core::Args args(argv);
  args.allow_only({"--out", "--preset"});
  const std::string source = args.positional(0, "RUN_OR_CHECKPOINT (a CEC or baseline run folder or checkpoint file)");
  if (!args.has("--out")) cec::fail_input("cec export", "--out", "the path of the file to write (policy.pt)", "none");
  // One loader for every method's run: config.yaml's method decides what is exported.
  auto run = cec::experiment::load_run(source);
  const auto method = cec::experiment::find_trained_method(run.files.method, run.files.config);
  std::printf("%s\n", method.export_run(run, args.get("--out"), args.get("--preset", "")).c_str());
  return 0;
}

}  // namespace

CEC_COMMAND("export", "write a trained CEC policy or baseline as a TorchScript module (docs/export.md)",
            "cec export RUN_OR_CHECKPOINT --out policy.pt [--preset NAME]\n"
            "  RUN_OR_CHECKPOINT  a CEC or baseline (dt, at, bc_rnn, bcq, cql) training run folder (its newest\n"
            "                     checkpoint) or a checkpoint file; the options come from the run's config.yaml\n"
            "  --out              the file to write (TorchScript archive with the metadata)\n"
            "  --preset           name recorded in the metadata (default: maze for discrete actions, manip otherwise)\n"
            "The file is loaded back and its first step compared with the native model's (within 1e-4;\n"
            "for a baseline, its native evaluation policy's, as `cec eval` runs it with greedy settings).\n"
            "Run it with `cec-run-policy policy.pt --env TASK` or torch.jit.load in Python.",
            run_export);
