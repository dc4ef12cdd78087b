// The paper's result tables (the paper's Tables 2, 3, A.5-A.8 and Figs. 3-6).
#include "cec/eval/paper_tables.h"

#include <cstdio>

#include "cec/core/error.h"

namespace cec::eval {

std::string PaperNumber::text() const {
  char buf[64];
  switch (kind) {
    case Kind::Figure:
      return "n/a (figure)";
    case Kind::Mean:
      std::snprintf(buf, sizeof buf, "%.1f", mean);
      return buf;
    case Kind::MeanStd:
      std::snprintf(buf, sizeof buf, "%.1f ± %.1f", mean, std);
      return buf;
  }
  return "";
}

namespace {

PaperNumber fig() { return {}; }
PaperNumber avg(double mean) { return {PaperNumber::Kind::Mean, mean, 0}; }
PaperNumber ms(double mean, double std) { return {PaperNumber::Kind::MeanStd, mean, std}; }

// Rows whose per-column numbers are figure-only and whose averages the paper lists.
std::vector<std::vector<PaperNumber>> averages_only(const std::vector<double>& averages, size_t columns) {
  std::vector<std::vector<PaperNumber>> out;
  for (double a : averages) {
    std::vector<PaperNumber> row(columns - 1, fig());
    row.push_back(avg(a));
    out.push_back(row);
  }
  return out;
}

std::vector<PaperTable> build() {
  std::vector<PaperTable> t;
  {
    PaperTable m;
    m.name = "main";
    m.title = "Maze tasks (paper: Fig. 3 / Table A.5)";
    m.rows = {"Ours (TD, auto)", "Ours (TD, fixed)", "Ours (LP)",         "DT (MD)",   "DT (SD)",
              "AT (MD)",         "AT (SD)",          "BC w/ expert data", "RL oracle", "Curriculum RL oracle"};
    m.columns = {"Goal Maze", "Watermaze", "Irreversible Path", "Average"};
    m.has_average = true;
    m.numbers = averages_only({51.4, 54.4, 32.4, 35.3, 11.7, 42.7, 33.4, 14.2, 40.6, 50.6}, m.columns.size());
    t.push_back(m);
  }
  {
    PaperTable g;
    g.name = "generalisation";
    g.title = "Generalisation on the maze tasks (paper: Fig. 4 / Table A.6)";
    g.rows = {"Ours (TD)", "Ours (LP)",           "DT (MD)", "DT (SD)", "AT (MD)", "AT (SD)", "BC w/ expert data",
              "RL oracle", "Curriculum RL oracle"};
    g.columns = {"Goal Maze (obstructed)",      "Irreversible Path (difficulty 1.0)",  "Goal Maze (action repeat 2)",
                 "Watermaze (action repeat 2)", "Irreversible Path (action repeat 2)", "Average"};
    g.has_average = true;
    g.numbers = averages_only({39.6, 27.8, 31.8, 13.6, 39.4, 29.2, 18.1, 30.0, 37.6}, g.columns.size());
    t.push_back(g);
  }
  {
    PaperTable r;
    r.name = "robomimic";
    r.title = "RoboMimic MH (paper: Table 2)";
    r.rows = {"Ours", "BC-RNN", "BCQ", "CQL"};
    r.columns = {"Lift", "Can"};
    r.numbers = {{ms(100.0, 0.0), ms(100.0, 0.0)},
                 {ms(100.0, 0.0), ms(96.0, 1.6)},
                 {ms(93.3, 0.9), ms(77.3, 6.8)},
                 {ms(11.3, 9.3), ms(0.0, 0.0)}};
    t.push_back(r);
  }
  {
    PaperTable a;
    a.name = "ablation";
    a.title = "Cross-episodic attention ablation (paper: Table 3)";
    a.rows = {"Ours", "Ours w/o cross-episodic attention"};
    a.columns = {"Goal Maze", "Watermaze", "Irreversible Path", "Lift", "Can"};
    a.numbers = {{ms(65.2, 6.7), ms(50.9, 6.6), ms(38.2, 7.0), ms(100.0, 0.0), ms(100.0, 0.0)},
                 {ms(35.0, 7.1), ms(20.0, 2.5), ms(3.8, 4.9), ms(75.9, 12.3), ms(99.3, 0.9)}};
    t.push_back(a);
  }
  {
    PaperTable c;
    c.name = "granularity";
    c.title = "Curriculum granularity, relative to Fine (paper: Fig. 5 / Table A.7)";
    c.rows = {"Fine", "Medium", "Coarse"};
    c.columns = {"Goal Maze", "Watermaze", "Irreversible Path", "Average"};
    c.has_average = true;
    c.reference_row = "Fine";
    c.reference_is_row = true;
    c.numbers.assign(c.rows.size(), std::vector<PaperNumber>(c.columns.size(), fig()));
    t.push_back(c);
  }
  {
    PaperTable x;
    x.name = "context";
    x.title = "Context length, relative to Ours (TD, auto) (paper: Fig. 6)";
    x.columns = {"Goal Maze", "Watermaze", "Irreversible Path"};
    x.reference_row = "Ours (TD, auto)";
    t.push_back(x);
  }
  {
    PaperTable rc;
    rc.name = "robomimic_curricula";
    rc.title = "RoboMimic curricula (paper: Table A.8)";
    rc.rows = {"Expertise-based curriculum", "Learning-progress-based curriculum", "CQL"};
    rc.columns = {"Lift", "Can", "Average"};
    rc.has_average = true;
    rc.numbers = {{ms(100.0, 0.0), ms(100.0, 0.0), avg(100.0)},
                  {ms(32.0, 17.0), ms(30.0, 2.8), avg(31.0)},
                  {ms(2.7, 0.9), ms(0.0, 0.0), avg(1.4)}};
    t.push_back(rc);
  }
  for (const auto& table : t) {
    check(!table.has_average || table.columns.back() == "Average", "paper table " + table.name + ": Average last");
    check(table.rows.empty() || table.numbers.size() == table.rows.size(), "paper table " + table.name + ": rows");
    for (const auto& row : table.numbers)
      check(row.size() == table.columns.size(), "paper table " + table.name + ": columns");
  }
  return t;
}

}  // namespace

const std::vector<PaperTable>& paper_tables() {
  static const std::vector<PaperTable> tables = build();
  return tables;
}

std::string paper_table_names() {
  std::string out;
  for (const auto& t : paper_tables()) out += (out.empty() ? "" : ", ") + t.name;
  return out;
}

const PaperTable& find_paper_table(const std::string& name) {
  for (const auto& t : paper_tables())
    if (t.name == name) return t;
  fail_input("command line", "--paper", "one of: " + paper_table_names(), "'" + name + "'");
}

}  // namespace cec::eval
