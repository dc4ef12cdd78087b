// Evaluation summaries read back for tables (`cec report`): summary.json as run_evaluation writes
// it (one flat JSON object), the paper's score of the summary under the paper's rule, and the
// search for summaries under folders.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "cec/eval/metrics.h"
#include "cec/eval/report.h"

namespace cec::eval {

// The column name of a task in the paper's tables: goal_maze -> "Goal Maze", watermaze ->
// "Watermaze", irreversible_path -> "Irreversible Path", lift -> "Lift", can -> "Can"; any other
// task: the task string itself.
std::string task_display_name(const std::string& task);

// One value of a flat JSON object: a string, a number, a boolean, null, or an array of those.
struct JsonValue {
  enum class Kind { String, Number, Bool, Null, Array };
  Kind kind = Kind::Null;
  std::string text;      // String: the decoded string
  double number = 0;     // Number
  bool boolean = false;  // Bool
  std::string raw;       // every kind: the value as written in the file (for error messages)
};

// Parses one JSON object whose values are scalars or arrays of scalars (nested objects are
// refused), strictly: RFC 8259 syntax, no duplicate keys, nothing but whitespace after it. Errors
// are input errors naming `where` and the byte offset.
std::map<std::string, JsonValue> parse_flat_json_object(const std::string& text, const std::string& where);

struct Summary {
  std::string file;     // the summary.json read
  std::string folder;   // its folder (the evaluation folder)
  std::string method;   // "method": the table row
  std::string setting;  // "setting" or, in older summaries, the task's display name: the column
  std::string suite, task;
  // "window" or "plain": the paper's rule for this result. manip is always plain (robomimic's
  // protocol); maze: the summary's "paper_rule", "window" when an older summary has none.
  std::string rule;
  MeanStd score;  // the score under `rule`, fractions in [0, 1]
  int runs = 0;
  std::string source;  // "source": the run folder or checkpoint evaluated
  // Both scores as stored ("success_*" and "plain_success_*"); plain.mean < 0 when an older
  // summary has no plain success.
  MeanStd window, plain{-1, 0};
  // "training_seed": the replicate the evaluated policy belongs to (the experiment runner's seeds);
  // -1 when the summary has none. cec report averages one cell's summaries over distinct seeds.
  int64_t training_seed = -1;

  // The table row run_evaluation returned when it wrote this summary (a reused evaluation).
  MethodResult result() const;
};

// Reads and checks one summary.json. A missing or ill-typed field is an input error naming the
// file, the key, what was expected and what was found. Older summaries: no "setting" -> the
// display name of "task"; no "suite" -> manip for lift/can, else maze; no "paper_rule" or
// "paper_score_mean" (or a rule that disagrees with the suite's) -> the score is recomputed from
// plain_success_* (plain) or success_* (window).
Summary read_summary(const std::string& path);

// The summary.json files under `roots`, in argument order: a root is a summary.json file, an
// evaluation folder (has summary.json: taken, not searched further) or a folder searched
// recursively (sub-folders in name order). Folders named step_<N> (the per-checkpoint evaluations
// of `cec eval --all-checkpoints`, whose parent's summary is the selected checkpoint) are never
// entered. A file found twice is listed once. A root that does not exist or holds no summary is an
// input error.
std::vector<std::string> find_summaries(const std::vector<std::string>& roots);

}  // namespace cec::eval
