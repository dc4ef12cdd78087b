// The paper's result tables as `cec report --paper TABLE` lays ours out beside them: row labels
// (summary "method", the eval config's `label`), column labels (summary "setting", the eval
// config's `setting`) and the paper's numbers (success %, DeepMind Lab and robosuite). The labels
// are a contract with the experiment scripts (docs/evaluation.md, "Tables: cec report").
#pragma once
#include <string>
#include <vector>

namespace cec::eval {

// One number of the paper, in %.
struct PaperNumber {
  enum class Kind { Figure, Mean, MeanStd };
  Kind kind = Kind::Figure;  // Figure: shown only in a figure of the paper ("n/a (figure)")
  double mean = 0, std = 0;
  std::string text() const;  // "65.2 ± 6.7", "51.4" or "n/a (figure)"
};

struct PaperTable {
  std::string name;   // the --paper name: main, generalisation, ...
  std::string title;  // "Maze tasks (paper: Fig. 3 / Table A.5)"
  // Row labels in the paper's order. Empty for `context`, whose rows are "Context <N>" for the
  // context lengths found (sorted by N).
  std::vector<std::string> rows;
  // Column labels in the paper's order; a last "Average" is computed (mean over the other columns).
  std::vector<std::string> columns;
  bool has_average = false;
  // Relative tables: each cell is the ratio of its mean to the mean of `reference_row` in the same
  // column (granularity: "Fine", one of the rows; context: "Ours (TD, auto)", not shown as a row).
  std::string reference_row;
  bool reference_is_row = false;
  std::vector<std::vector<PaperNumber>> numbers;  // [row][column]; empty for context (figure only)
};

const std::vector<PaperTable>& paper_tables();
// The table named `name`, or an input error (key --paper) listing the allowed names.
const PaperTable& find_paper_table(const std::string& name);
std::string paper_table_names();  // "main, generalisation, ..."

}  // namespace cec::eval
