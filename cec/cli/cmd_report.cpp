// `cec report RUN_DIRS... [--paper TABLE] [--out DIR]`: merges the summary.json of several
// evaluations into one table (rows = summary "method", columns = "setting"), optionally in the
// shape of one of the paper's tables with its numbers beside ours; prints the markdown and writes
// DIR/report.md and DIR/report.png.
#include <cstdio>
#include <map>

#include "cec/cli/command.h"
#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/eval/results_table.h"

namespace {

const char* kReportHelp =
    "cec report RUN_DIRS... [--paper TABLE] [--out DIR] [--rename 'OLD=NEW' ...]\n"
    "\n"
    "Merges evaluation summaries into one table (docs/evaluation.md, \"Tables: cec report\").\n"
    "  RUN_DIRS        evaluation folders (with the summary.json of `cec eval`), or folders searched\n"
    "                  recursively for them; step_<N>/ folders of an --all-checkpoints evaluation are\n"
    "                  skipped (their parent's summary is the selected checkpoint)\n"
    "                  rows = the summary's method (eval `label=`), columns = its setting (eval\n"
    "                  `setting=`, default the task: Goal Maze, Watermaze, Irreversible Path, Lift, Can);\n"
    "                  each cell is the paper's rule, mean ± std over runs (window for in-context\n"
    "                  methods, plain success for oracles, baselines and Lift/Can)\n"
    "  --paper TABLE   the paper's rows, columns and numbers beside ours: main, generalisation,\n"
    "                  robomimic, ablation, granularity, context, robomimic_curricula\n"
    "  --out DIR       also write DIR/report.md and DIR/report.png (grouped bar chart); default: none\n"
    "  --rename OLD=NEW  read the row OLD as NEW (repeatable), e.g. 'Ours (TD, fixed)=Ours' for the\n"
    "                  ablation table, whose maze \"Ours\" is the task-difficulty agent\n"
    "Prints the markdown table; with several training seeds per cell, also the paired differences (same\n"
    "seed) of each \"Ours...\" row to its ablations and to BC w/ expert data, per column.";

int run_report(const std::vector<std::string>& argv) {
  const cec::core::Args args(argv);
  args.allow_only({"--paper", "--out", "--rename"});
  std::map<std::string, std::string> renames;
  for (const auto& r : args.get_all("--rename")) {
    const auto eq = r.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == r.size())
      cec::fail_input("command line", "--rename", "OLD=NEW (a row label and its new name)", "'" + r + "'");
    renames[r.substr(0, eq)] = r.substr(eq + 1);
  }
  if (!args.overrides().empty())
    cec::fail_input("command line", "RUN_DIRS", "folders (cec report takes no key=value overrides)",
                    "'" + args.overrides().front() + "'");
  if (args.positionals().empty())
    cec::fail_input("command line", "RUN_DIRS", "at least one evaluation folder or folder holding some", "nothing");
  const std::string paper = args.get("--paper");
  if (args.has("--paper")) cec::eval::find_paper_table(paper);  // an unknown name fails before any reading
  if (args.has("--out") && args.get("--out").empty()) cec::fail_input("command line", "--out", "a folder", "nothing");

  std::vector<cec::eval::Summary> summaries;
  for (const auto& file : cec::eval::find_summaries(args.positionals())) {
    summaries.push_back(cec::eval::read_summary(file));
    const auto it = renames.find(summaries.back().method);
    if (it != renames.end()) summaries.back().method = it->second;
  }
  const auto table = cec::eval::build_table(summaries, paper);
  const std::string paired = cec::eval::paired_markdown(table);
  const std::string markdown = cec::eval::table_markdown(table) + (paired.empty() ? "" : "\n" + paired);
  std::printf("%s", markdown.c_str());
  if (args.has("--out")) {
    const std::string out = args.get("--out");
    cec::core::ensure_dir(out);
    cec::core::atomic_write_text(out + "/report.md", markdown);
    cec::eval::write_grouped_bar_chart(cec::eval::table_chart(table), out + "/report.png");
    std::printf("\nWrote %s/report.md and %s/report.png\n", out.c_str(), out.c_str());
  }
  return 0;
}

}  // namespace

CEC_COMMAND("report", "merge evaluation summaries into the paper's tables (markdown + PNG)", kReportHelp, run_report);
