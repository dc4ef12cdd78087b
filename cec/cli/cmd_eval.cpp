// `cec eval CONFIG --checkpoint PATH [--all-checkpoints] [--video FILE] [key.sub=value ...]`:
// evaluates a trained run or an RL oracle with the paper's protocol (maze tasks) or robomimic's
// (Lift, Can) and writes episodes.csv and summary.json into runs/<name>/.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>

#include "cec/cli/command.h"
#include "cec/core/csv.h"
#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/json.h"
#include "cec/core/yaml_bind.h"
#include "cec/dist/group.h"
#include "cec/eval/eval_run.h"
#include "cec/experiment/evaluation_reuse.h"
#include "cec/experiment/policy_loading.h"
#include "cec/train/checkpoint.h"

namespace {

namespace fs = std::filesystem;

const char* kEvalHelp =
    "cec eval CONFIG --checkpoint PATH [--all-checkpoints] [--video FILE.mp4] [key.sub=value ...]\n"
    "\n"
    "Evaluates a policy with memory carried across the test episodes of each run (docs/evaluation.md).\n"
    "  CONFIG          YAML with name, runs_dir, policy (trained|ppo), reset_each_episode (left out:\n"
    "                  the policy's own rule), label, greedy,\n"
    "                  suite (maze|manip), env (maze options) or manip (task lift|can, horizon,\n"
    "                  cameras), eval (runs, batch, threads, seed, sequencing), checkpoints, video;\n"
    "                  see scripts/configs/eval_*.yaml\n"
    "  --checkpoint    trained: a training run folder (newest checkpoint) or a checkpoint file, of CEC\n"
    "                  or of a baseline (dt, at, bc_rnn, bcq, cql: the run's config.yaml method decides);\n"
    "                  ppo: a policy file or a `cec collect ppo` run folder (policy_final.pt)\n"
    "  --all-checkpoints  (= checkpoints=all) evaluate every checkpoint of the run folder into\n"
    "                  <name>/step_<N>/ and report the best by plain success (robomimic's rule)\n"
    "  --video FILE    (= video=FILE) MP4/AVI of run 0's first video_episodes episodes\n"
    "  --fresh         evaluate again even where the folder holds this very evaluation\n"
    "  --record STORE  also write every episode played to the episode store STORE (new or empty),\n"
    "                  each state labelled with the exploring demonstrator's action there: DAgger's\n"
    "                  data on the policy's own states (maze suite; docs/science.md); evaluates afresh\n"
    "Writes runs/<name>/episodes.csv (run,level,difficulty,episode,test,return,success,length),\n"
    "summary.json, and prints the result as a markdown table row. An evaluation resumes: a folder\n"
    "(or step_<N>/ folder) whose evaluated.yaml records the same resolved config and policy file\n"
    "(size, modification time) is reused without loading the policy (not in a distributed job).";

std::string with_suffix(const std::string& path, const std::string& suffix) {
  if (path.empty()) return path;
  const fs::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

int run_eval(const std::vector<std::string>& argv) {
  const cec::core::Args args(argv, {"--all-checkpoints", "--fresh"});
  args.allow_only({"--checkpoint", "--all-checkpoints", "--video", "--fresh", "--record"});
  const std::string file = args.positional(0, "CONFIG");
  const std::string checkpoint = args.get("--checkpoint");
  if (checkpoint.empty()) cec::fail_input("command line", "--checkpoint", "a run folder or checkpoint", "nothing");
  std::vector<std::string> overrides = args.overrides();
  if (args.has("--all-checkpoints")) overrides.push_back("checkpoints=all");
  if (args.has("--video")) overrides.push_back("video=" + args.get("--video"));
  auto config = cec::config::load_options<cec::eval::EvalConfig>(file, overrides);
  cec::eval::validate(config, file);
  const std::string out_dir = config.runs_dir + "/" + config.name;
  // In a distributed job (`cec launch`) the runs are shared out over the ranks and every rank gets
  // the merged result (run_evaluation); rank 0 alone writes files and prints.
  const auto group = cec::dist::world();
  const bool lead = !group || group->is_lead();
  cec::core::ensure_dir(out_dir);
  if (lead) cec::core::atomic_write_text(out_dir + "/config.yaml", cec::config::dump(cec::config::to_yaml(config)));
  // One evaluation (config c, policy file `path`, into `dir`): reused when the folder holds it.
  // Not in a distributed job, whose ranks must all take part in the evaluation's collectives.
  const bool may_reuse = !group && !args.has("--fresh");
  const std::string record = args.get("--record");
  if (!record.empty() && config.checkpoints != cec::eval::CheckpointChoice::kNewest)
    cec::fail_input("command line", "--record", "one evaluated checkpoint (checkpoints newest)",
                    "--record with checkpoints all");
  auto evaluate = [&](const cec::eval::EvalConfig& c, const std::string& path, const std::string& dir) {
    // A video asked for and missing is made again (the summary alone would not make it). An
    // evaluation that is not reused still replaces the folder's evaluated.yaml.
    const bool allow = may_reuse && (c.video.empty() || cec::core::file_exists(c.video));
    bool reused = false;
    auto row = cec::experiment::evaluate_config(c, path, dir, allow, lead, &reused, record);
    if (reused) spdlog::info("eval: reusing {} (the same config and policy file; --fresh evaluates again)", dir);
    return row;
  };

  if (config.checkpoints == cec::eval::CheckpointChoice::kNewest) {
    const auto row = evaluate(config, cec::experiment::resolve_policy_file(config.policy, checkpoint), out_dir);
    if (lead) std::printf("%s", cec::eval::markdown_table({row}).c_str());
    return 0;
  }

  // Every checkpoint of the run, then robomimic's maximum.
  if (!fs::is_directory(checkpoint))
    cec::fail_input("command line", "--checkpoint", "a training run folder (checkpoints=all)", "'" + checkpoint + "'");
  const auto all = cec::train::list_checkpoints(checkpoint + "/checkpoints");
  if (all.empty()) cec::fail_input(checkpoint, "checkpoints/", "at least one checkpoint", "none");
  const std::string label = config.label.empty() ? checkpoint : config.label;
  std::vector<cec::eval::MethodResult> rows;
  std::string csv = "step,checkpoint,success_mean,success_std,plain_success_mean,plain_success_std\n";
  for (const auto& [step, path] : all) {
    // Every step's summary.json names the method by its label (the selected one is copied up as
    // <name>/summary.json, which `cec report` reads); the printed rows say the step.
    auto c = config;
    c.label = label;
    c.video = with_suffix(config.video, "_step" + std::to_string(step));
    rows.push_back(evaluate(c, path, out_dir + "/step_" + std::to_string(step)));
    rows.back().method = label + " @ step " + std::to_string(step);
    const auto& r = rows.back();
    csv += std::to_string(step) + "," + path;
    for (const double v : {r.score.mean, r.score.std, r.plain.mean, r.plain.std}) csv += "," + cec::core::csv_number(v);
    csv += "\n";
  }
  if (!lead) return 0;
  cec::core::atomic_write_text(out_dir + "/checkpoints.csv", csv);
  const size_t best = cec::eval::best_checkpoint(rows);
  auto result = rows[best];
  result.method = label + " (max over " + std::to_string(rows.size()) + " checkpoints: step " +
                  std::to_string(all[best].first) + ")";
  const std::string best_dir = out_dir + "/step_" + std::to_string(all[best].first);
  const std::string best_summary = best_dir + "/summary.json";
  const std::string summary = cec::core::JsonLine::extending(cec::core::read_text(best_summary), best_summary)
                                  .add("selected_by", "max plain success over checkpoints")
                                  .add("selected_step", all[best].first)
                                  .add("checkpoints_evaluated", static_cast<int64_t>(rows.size()))
                                  .str();
  cec::core::atomic_write_text(out_dir + "/summary.json", summary + "\n");
  rows.push_back(result);
  std::printf("%s", cec::eval::markdown_table(rows).c_str());
  return 0;
}

}  // namespace

CEC_COMMAND("eval", "evaluate a trained policy or RL oracle (memory across episodes)", kEvalHelp, run_eval);
