// Tables of several evaluations.
#include "cec/eval/results_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <regex>

#include "cec/core/error.h"
#include "cec/eval/seed_stats.h"

namespace cec::eval {

namespace {

const char* kDash = "—";
const char* kExtraMark = " †";

int index_of(const std::vector<std::string>& v, const std::string& s) {
  const auto it = std::find(v.begin(), v.end(), s);
  return it == v.end() ? -1 : static_cast<int>(it - v.begin());
}

// "Context <N>": N, or -1.
long long context_length(const std::string& label) {
  static const std::regex re("^Context ([0-9]{1,9})$");
  std::smatch m;
  return std::regex_match(label, m, re) ? std::stoll(m[1]) : -1;
}

std::string pct(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", 100 * fraction);
  return buf;
}

std::string pct_std(const MeanStd& m) { return pct(m.mean) + " ± " + pct(m.std); }

std::string ratio(double r) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", r);
  return buf;
}

TableCell cell_of(const Summary& s) {
  TableCell c;
  c.present = true;
  c.score = s.score;
  c.rule = s.rule;
  c.runs = s.runs;
  c.file = s.file;
  c.per_seed = {{s.training_seed, s.score.mean, s.plain.mean}};
  return c;
}

void set_relative(TableCell& c, const TableCell& ref) {
  c.relative_ok = ref.score.mean > 0;
  if (c.relative_ok) {
    c.relative = c.score.mean / ref.score.mean;
    c.relative_std = c.score.std / ref.score.mean;
  }
}

}  // namespace

ResultTable build_table(const std::vector<Summary>& summaries, const std::string& paper) {
  ResultTable t;
  t.summaries = summaries;
  t.paper = paper;
  const PaperTable* p = paper.empty() ? nullptr : &find_paper_table(paper);
  // context: the reference row is an input but not a row of the table.
  const bool context = p && !p->reference_row.empty() && !p->reference_is_row;

  // Rows and columns: the paper's first, then ours in the order first seen.
  std::vector<std::string> paper_columns;
  if (p) {
    t.title = p->title;
    t.rows = p->rows;
    paper_columns = p->columns;
    if (p->has_average) paper_columns.pop_back();
    t.relative = !p->reference_row.empty();
    t.reference_row = p->reference_row;
  } else {
    t.title = "Evaluation results";
  }
  t.columns = paper_columns;
  std::vector<std::string> context_rows, extra_rows, extra_columns;
  for (const auto& s : summaries) {
    const bool is_reference = context && s.method == p->reference_row;
    if (!is_reference && context && context_length(s.method) >= 0) {
      if (index_of(context_rows, s.method) < 0) context_rows.push_back(s.method);
    } else if (!is_reference && index_of(t.rows, s.method) < 0 && index_of(extra_rows, s.method) < 0) {
      extra_rows.push_back(s.method);
    }
    if (index_of(t.columns, s.setting) < 0 && index_of(extra_columns, s.setting) < 0)
      extra_columns.push_back(s.setting);
  }
  std::stable_sort(context_rows.begin(), context_rows.end(),
                   [](const std::string& a, const std::string& b) { return context_length(a) < context_length(b); });
  t.rows.insert(t.rows.end(), context_rows.begin(), context_rows.end());
  const size_t n_paper_rows = p ? t.rows.size() : 0;
  t.rows.insert(t.rows.end(), extra_rows.begin(), extra_rows.end());
  t.extra_row.assign(t.rows.size(), false);
  for (size_t r = n_paper_rows; r < t.rows.size(); ++r) t.extra_row[r] = p != nullptr;
  // Average: the paper's (averaging the paper's columns, extras after it) or ours (more than one column).
  if (p && p->has_average) {
    t.columns.push_back("Average");
    t.average_column = static_cast<int>(t.columns.size()) - 1;
  }
  t.columns.insert(t.columns.end(), extra_columns.begin(), extra_columns.end());
  if (!p && t.columns.size() > 1) {
    t.columns.push_back("Average");
    t.average_column = static_cast<int>(t.columns.size()) - 1;
  }
  t.extra_column.assign(t.columns.size(), false);
  if (p)
    for (size_t c = 0; c < t.columns.size(); ++c) t.extra_column[c] = index_of(p->columns, t.columns[c]) < 0;

  // Cells, with the paper's numbers where the paper has the (row, column).
  t.cells.assign(t.rows.size(), std::vector<TableCell>(t.columns.size()));
  if (p)
    for (size_t r = 0; r < t.rows.size(); ++r)
      for (size_t c = 0; c < t.columns.size(); ++c) {
        const int pr = index_of(p->rows, t.rows[r]), pc = index_of(p->columns, t.columns[c]);
        TableCell& cell = t.cells[r][c];
        if (pc < 0 || t.extra_row[r]) continue;
        cell.in_paper = true;
        if (pr >= 0 && !p->numbers.empty()) cell.paper = p->numbers[pr][pc];  // context rows: figure only
      }
  std::vector<TableCell> reference(t.columns.size());  // context: the reference row's cells
  std::map<const TableCell*, std::vector<const Summary*>> members;  // the summaries of each cell
  for (const auto& s : summaries) {
    const int c = index_of(t.columns, s.setting);
    const bool is_reference = context && s.method == p->reference_row;
    TableCell& cell = is_reference ? reference[c] : t.cells[index_of(t.rows, s.method)][c];
    auto& in_cell = members[&cell];
    for (const Summary* other : in_cell)
      if (s.training_seed < 0 || other->training_seed < 0 || other->training_seed == s.training_seed)
        fail_input(s.file, "method, setting",
                   "one summary per (row, column) of the table, or one per training seed (distinct training_seed)",
                   "a second summary for ('" + s.method + "', '" + s.setting + "')" +
                       (s.training_seed >= 0 ? " of training seed " + std::to_string(s.training_seed) : "") +
                       "; the first is " + other->file);
    in_cell.push_back(&s);
    const bool in_paper = cell.in_paper;
    const PaperNumber number = cell.paper;
    if (in_cell.size() == 1) {
      cell = cell_of(s);
    } else {
      std::vector<double> scores;
      for (const Summary* m : in_cell) scores.push_back(m->score.mean);
      const SeedInterval over = interval_over_seeds(scores);
      cell.seeds = over.n;
      cell.score = {over.mean, over.half_width()};
      cell.lo = over.lo;
      cell.hi = over.hi;
      cell.runs = std::min(cell.runs, s.runs);
      cell.file += ", " + s.file;
      cell.per_seed.push_back({s.training_seed, s.score.mean, s.plain.mean});
    }
    cell.in_paper = in_paper;
    cell.paper = number;
  }

  // Relative tables: every column with results needs its reference.
  if (t.relative) {
    const int ref_row = p->reference_is_row ? index_of(t.rows, p->reference_row) : -1;
    for (size_t c = 0; c < t.columns.size(); ++c) {
      if (static_cast<int>(c) == t.average_column) continue;
      const TableCell& ref = ref_row >= 0 ? t.cells[ref_row][c] : reference[c];
      std::string with_results;
      for (size_t r = 0; r < t.rows.size(); ++r)
        if (t.cells[r][c].present) with_results += (with_results.empty() ? "'" : ", '") + t.rows[r] + "'";
      if (with_results.empty()) continue;
      if (!ref.present)
        fail_input("cec report --paper " + p->name,
                   "reference row '" + p->reference_row + "', column '" + t.columns[c] + "'",
                   "a summary with method '" + p->reference_row + "' and setting '" + t.columns[c] +
                       "' among the inputs (the values of this table are relative to it)",
                   "none (results in this column: " + with_results + ")");
      for (size_t r = 0; r < t.rows.size(); ++r)
        if (t.cells[r][c].present) set_relative(t.cells[r][c], ref);
    }
  }

  if (context) t.reference = reference;

  // Average: over the paper's columns (ours: every other column), when the row has all of them.
  if (t.average_column >= 0) {
    for (size_t r = 0; r < t.rows.size(); ++r) {
      TableCell& avg = t.cells[r][t.average_column];
      double sum = 0, rel_sum = 0;
      int n = 0;
      bool all = true, rel_all = true;
      for (size_t c = 0; c < t.columns.size(); ++c) {
        if (static_cast<int>(c) == t.average_column || (p && t.extra_column[c])) continue;
        const TableCell& cell = t.cells[r][c];
        all = all && cell.present;
        if (!cell.present) continue;
        sum += cell.score.mean;
        rel_all = rel_all && cell.relative_ok;
        rel_sum += cell.relative;
        ++n;
      }
      if (!all || n == 0) continue;
      avg.present = true;
      avg.score = {sum / n, 0};
      avg.relative_ok = t.relative && rel_all;
      if (avg.relative_ok) avg.relative = rel_sum / n;
    }
  }
  return t;
}

std::string table_markdown(const ResultTable& t) {
  std::string out = "## " + t.title + "\n\n";
  out +=
      "Ours: success % on the project's re-created tasks (envs/), not DeepMind Lab / robosuite; the paper's "
      "numbers are DeepMind Lab's and robosuite's.\n";
  int min_runs = 0, max_runs = 0;
  for (const auto& s : t.summaries) {
    min_runs = min_runs == 0 ? s.runs : std::min(min_runs, s.runs);
    max_runs = std::max(max_runs, s.runs);
  }
  const std::string runs =
      min_runs == max_runs ? std::to_string(max_runs) : std::to_string(min_runs) + " to " + std::to_string(max_runs);
  out +=
      "Cells: the paper's rule, mean ± std over runs (sliding-window maximum for the in-context methods, plain "
      "success for oracles, baselines and RoboMimic (Lift, Can)); " +
      std::to_string(t.summaries.size()) + " summaries of " + runs + " runs each.\n";
  bool seeded = false;
  for (const auto& row : t.cells)
    for (const auto& cell : row) seeded = seeded || cell.seeds >= 2;
  if (seeded)
    out += "A cell with \"(N seeds)\": the mean over N training seeds of each seed's score (the mean over its runs) "
           "and the 95% Student-t interval over seeds [low, high].\n";
  if (t.relative)
    out += "Values relative to the row '" + t.reference_row +
           "' of the same column (ratio of means), the absolute score % in parentheses.\n";
  if (t.average_column >= 0)
    out += std::string("Average: the mean of the row's cells over ") +
           (t.paper.empty() ? "the other columns" : "the paper's columns") + ", only when the row has all of them.\n";
  if (!t.paper.empty())
    out += "Each cell: ours (paper: the paper's number; \"n/a (figure)\": shown only in a figure).\n";
  out += "\n| Method |";
  std::string rule = "|---|";
  for (size_t c = 0; c < t.columns.size(); ++c) {
    out += " " + t.columns[c] + (t.extra_column[c] ? kExtraMark : "") + " |";
    rule += "---|";
  }
  out += "\n" + rule + "\n";
  bool any_extra = std::count(t.extra_column.begin(), t.extra_column.end(), true) > 0;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    any_extra = any_extra || t.extra_row[r];
    out += "| " + t.rows[r] + (t.extra_row[r] ? kExtraMark : "") + " |";
    for (size_t c = 0; c < t.columns.size(); ++c) {
      const TableCell& cell = t.cells[r][c];
      const bool average = static_cast<int>(c) == t.average_column;
      std::string text = kDash;
      if (cell.present) {
        std::string absolute = average ? pct(cell.score.mean) : pct_std(cell.score);
        if (!average && cell.seeds >= 2)
          absolute = pct(cell.score.mean) + " [" + pct(cell.lo) + ", " + pct(cell.hi) + "] (" +
                     std::to_string(cell.seeds) + " seeds)";
        if (!t.relative)
          text = absolute;
        else
          text = (cell.relative_ok ? ratio(cell.relative) : std::string("n/a (reference 0)")) + " (" + absolute + ")";
      }
      if (cell.in_paper) text += " (paper: " + cell.paper.text() + ")";
      out += " " + text + " |";
    }
    out += "\n";
  }
  out += "\n";
  if (!t.reference.empty()) {
    out += "Reference '" + t.reference_row + "':";
    for (size_t c = 0; c < t.columns.size(); ++c)
      out += std::string(c ? "," : "") + " " + t.columns[c] + " " +
             (t.reference[c].present ? pct_std(t.reference[c].score) : std::string(kDash));
    out += ".\n";
  }
  if (any_extra) out += "† ours only: not in the paper's table.\n";
  out += "Sources:\n";
  for (const auto& s : t.summaries)
    out += "- " + s.method + " | " + s.setting + ": " + s.folder + " (" + s.rule + ", " + std::to_string(s.runs) +
           " runs)\n";
  return out;
}

std::string paired_markdown(const ResultTable& t) {
  std::string lines, unpaired;
  for (size_t c = 0; c < t.columns.size(); ++c) {
    if (static_cast<int>(c) == t.average_column) continue;
    for (size_t a = 0; a < t.rows.size(); ++a) {
      if (t.rows[a].rfind("Ours", 0) != 0) continue;
      const std::string ablation = t.rows[a] + " w/o cross-episodic attention";
      for (const std::string& other : {ablation, ablation + ", memory kept", std::string("BC w/ expert data")}) {
        const int b = index_of(t.rows, other);
        if (b < 0) continue;
        const TableCell &x = t.cells[a][c], &y = t.cells[b][c];
        if (x.seeds < 2 || y.seeds < 2) continue;
        std::vector<double> xs, ys, xp, yp;
        bool plain = true;
        for (const auto& sx : x.per_seed)
          for (const auto& sy : y.per_seed)
            if (sx.seed == sy.seed) {
              xs.push_back(sx.score);
              ys.push_back(sy.score);
              xp.push_back(sx.plain);
              yp.push_back(sy.plain);
              plain = plain && sx.plain >= 0 && sy.plain >= 0;
            }
        if (xs.size() != x.per_seed.size() || xs.size() != y.per_seed.size()) {
          unpaired += "- " + t.columns[c] + ": " + t.rows[a] + " and " + other +
                      " were not trained on the same seeds (not paired)\n";
          continue;
        }
        const auto score = paired_difference(xs, ys, "paired difference");
        lines += "| " + t.columns[c] + " | " + t.rows[a] + " − " + other + " | " + format_interval_pct(score, true) +
                 " | " + (plain ? format_interval_pct(paired_difference(xp, yp, "paired difference"), true) : kDash) +
                 " | " + std::to_string(score.n) + " |\n";
      }
    }
  }
  if (lines.empty() && unpaired.empty()) return "";
  std::string out =
      "Paired differences (same training seed, same data, same evaluation seeds): mean over seeds of the "
      "per-seed difference, 95% Student-t interval, in points.\n\n";
  if (!lines.empty())
    out += "| Column | Difference | Score (paper's rule) [95% CI] | Plain success [95% CI] | Seeds |\n"
           "|---|---|---|---|---|\n" +
           lines;
  if (!unpaired.empty()) out += "\n" + unpaired;
  return out + "\n";
}

GroupedBarChart table_chart(const ResultTable& t) {
  GroupedBarChart chart;
  chart.title = t.title;
  chart.groups = t.columns;
  chart.percent = !t.relative;
  chart.reference_label = "paper's number";
  const double nan = std::nan("");
  for (size_t r = 0; r < t.rows.size(); ++r) {
    BarSeries s;
    s.label = t.rows[r] + (t.extra_row[r] ? " (ours only)" : "");  // words, not a dagger mark: plain in every chart font
    for (size_t c = 0; c < t.columns.size(); ++c) {
      const TableCell& cell = t.cells[r][c];
      const bool average = static_cast<int>(c) == t.average_column;
      double v = nan, sd = nan, ref = nan;
      if (cell.present && !t.relative) v = cell.score.mean, sd = average ? nan : cell.score.std;
      if (cell.present && t.relative && cell.relative_ok) v = cell.relative, sd = average ? nan : cell.relative_std;
      if (!t.relative && cell.in_paper && cell.paper.kind != PaperNumber::Kind::Figure) ref = cell.paper.mean / 100;
      s.value.push_back(v);
      s.std.push_back(sd);
      s.reference.push_back(ref);
    }
    chart.series.push_back(s);
  }
  return chart;
}

}  // namespace cec::eval
