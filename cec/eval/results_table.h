// Tables of several evaluations (`cec report`): summaries merged into rows (summary "method") and
// columns (summary "setting"), either in the order first seen or in the shape of one of the
// paper's tables with the paper's numbers beside ours (cec/eval/paper_tables.h).
#pragma once
#include <string>
#include <vector>

#include "cec/eval/metrics.h"
#include "cec/eval/paper_tables.h"
#include "cec/eval/report.h"
#include "cec/eval/summary.h"

namespace cec::eval {

struct TableCell {
  bool present = false;  // ours: a summary (or, in the Average column, every averaged column)
  MeanStd score;         // the paper's-rule score, fractions; Average: the mean of the row's means
  std::string rule;      // "window" or "plain" (not set in the Average column)
  int runs = 0;
  std::string file;  // the summary it came from (not set in the Average column)
  // Summaries of several training seeds (distinct "training_seed"): score.mean is the mean over
  // seeds of each seed's score, [lo, hi] its 95% t-interval over seeds (cec/eval/seed_stats.h) and
  // score.std its half width; seeds = 0 for a cell of one summary (mean ± std over its runs).
  int seeds = 0;
  double lo = 0, hi = 0;
  // Each summary's training seed and scores (fractions), in input order: what paired differences
  // match by seed. plain < 0: the summary has no plain success.
  struct SeedScore {
    int64_t seed = -1;
    double score = 0, plain = -1;
  };
  std::vector<SeedScore> per_seed;
  // Relative tables: the ratio of score.mean to the reference's mean in the same column (its std:
  // score.std over the reference's mean); false when the reference's mean is 0.
  bool relative_ok = false;
  double relative = 0, relative_std = 0;
  bool in_paper = false;  // the paper has this (row, column): `paper` is its number
  PaperNumber paper;
};

struct ResultTable {
  std::string title;
  std::string paper;  // the --paper table's name; empty = ours only
  std::vector<std::string> rows, columns;
  std::vector<bool> extra_row, extra_column;  // ours only: not a row / column of the paper's table
  int average_column = -1;                    // index of "Average", -1 = none
  bool relative = false;
  std::string reference_row;                  // relative tables: the row every column is divided by
  std::vector<std::vector<TableCell>> cells;  // [row][column]
  // context (a reference that is not a row): the reference's cells, one per column.
  std::vector<TableCell> reference;
  std::vector<Summary> summaries;  // the inputs, in order
};

// Merges summaries (in input order) into a table. One cell holds one summary, or one summary per
// training seed (each with a distinct "training_seed"), averaged over seeds with an interval. paper empty: rows and columns in the order first
// seen, an "Average" column when there is more than one column. paper = a name of paper_tables():
// the paper's rows and columns in its order, ours not in it appended (extra_row / extra_column).
// Input errors: an unknown table (listing the names), two summaries for one (row, column) (naming
// both files), a relative table's reference missing in a column that has results (naming the row
// and the column).
ResultTable build_table(const std::vector<Summary>& summaries, const std::string& paper);

// The markdown: title, what the cells are, the table, and the sources.
std::string table_markdown(const ResultTable& table);

// Paired differences over training seeds (same seed, same data, same evaluation seeds), one line
// per column where both rows have the same set of >= 2 seeds: every row "Ours..." minus its
// ablations (the row's label + " w/o cross-episodic attention", and + ", memory kept") and minus
// "BC w/ expert data", on the paper's-rule score and on plain success, with 95% t-intervals of the
// per-seed differences. Empty when no pair has seeds in common; a pair whose seed sets differ is
// named as not paired.
std::string paired_markdown(const ResultTable& table);

// The grouped bar chart of a table (groups = columns, bars = rows; relative tables plot ratios,
// paper tables mark the paper's numbers).
GroupedBarChart table_chart(const ResultTable& table);

}  // namespace cec::eval
