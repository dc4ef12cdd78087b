// `cec report`: hand-written summary.json files merged into tables (cells against hand-computed
// means, Average, the relative values of granularity and context), the paper's numbers in their
// cells, "—" where ours are missing, the errors (duplicate cell, unknown table, missing reference,
// bad fields), older summaries, the recursive search skipping step_<N>/, and the real binary
// writing a PNG of the expected size.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/eval/results_table.h"
#include "cec/eval/summary.h"
#include "cli_run.h"
#include "test_paths.h"

using namespace cec;
namespace fs = std::filesystem;

namespace {

std::string temp_root(const std::string& name) {
  const std::string root = std::string(CEC_BINARY_DIR) + "/test_report_tables/" + name;
  fs::remove_all(root);
  fs::create_directories(root);
  return root;
}

struct Fake {
  std::string method, setting;
  double mean = 0, std = 0;
  std::string rule = "window";  // "plain": paper score = plain success
  std::string task = "goal_maze", suite = "maze";
  int runs = 20;
};

// A summary.json as run_evaluation writes it (the window and plain scores differ, so that a cell
// shows which one was taken).
std::string write_summary(const std::string& dir, const Fake& f) {
  fs::create_directories(dir);
  const double window = f.rule == "window" ? f.mean : std::min(1.0, f.mean + 0.25);
  const double plain = f.rule == "plain" ? f.mean : f.mean / 2;
  std::ofstream(dir + "/summary.json")
      << "{\"method\": \"" << f.method << "\", \"source\": \"runs/x\", \"suite\": \"" << f.suite << "\", \"task\": \""
      << f.task << "\", \"setting\": \"" << f.setting << "\", \"test_difficulty\": 2, \"sequencing\": \"none\", "
      << "\"runs\": " << f.runs << ", \"test_episodes\": 100, \"success_mean\": " << window
      << ", \"success_std\": 0.01, \"run_scores\": [0.5, 0.25], \"plain_success_mean\": " << plain
      << ", \"plain_success_std\": 0.02, \"run_plain\": [], \"paper_rule\": \"" << f.rule
      << "\", \"paper_score_mean\": " << f.mean << ", \"paper_score_std\": " << f.std
      << ", \"policy_steps\": 100, \"seconds\": 1.5, \"steps_per_s\": 66.7}\n";
  return dir + "/summary.json";
}

std::vector<eval::Summary> read_all(const std::vector<std::string>& roots) {
  std::vector<eval::Summary> out;
  for (const auto& f : eval::find_summaries(roots)) out.push_back(eval::read_summary(f));
  return out;
}

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("no input error");
  return "";
}

}  // namespace

TEST_CASE("report: rows and columns in the order first seen, cells and Average hand-computed") {
  const std::string root = temp_root("plain");
  write_summary(root + "/1", {"Ours", "Goal Maze", 0.5, 0.1});
  write_summary(root + "/2", {"RL oracle", "Goal Maze", 0.2, 0.0, "plain"});
  write_summary(root + "/3", {"Ours", "Watermaze", 0.3, 0.05, "window", "watermaze"});
  const auto t = eval::build_table(read_all({root}), "");
  REQUIRE(t.rows == std::vector<std::string>{"Ours", "RL oracle"});
  REQUIRE(t.columns == std::vector<std::string>{"Goal Maze", "Watermaze", "Average"});
  CHECK(t.cells[0][2].score.mean == Approx(0.4));
  CHECK_FALSE(t.cells[1][2].present);
  const std::string md = eval::table_markdown(t);
  INFO(md);
  CHECK_THAT(md, Catch::Contains("| Method | Goal Maze | Watermaze | Average |"));
  CHECK_THAT(md, Catch::Contains("| Ours | 50.0 ± 10.0 | 30.0 ± 5.0 | 40.0 |"));
  // The oracle's cell is its plain success (the paper's rule), not the window score.
  CHECK_THAT(md, Catch::Contains("| RL oracle | 20.0 ± 0.0 | — | — |"));
  CHECK_THAT(md, Catch::Contains("3 summaries of 20 runs each"));
  CHECK_THAT(md, Catch::Contains("not DeepMind Lab / robosuite"));
  CHECK_THAT(md, Catch::Contains("- RL oracle | Goal Maze: " + root + "/2 (plain, 20 runs)"));
  // One column: no Average.
  CHECK(eval::build_table(read_all({root + "/1"}), "").columns == std::vector<std::string>{"Goal Maze"});
}

TEST_CASE("a summary read back gives the evaluation's row: both scores, the rule, runs, source") {
  const std::string root = temp_root("summary_row");
  const auto w = eval::read_summary(write_summary(root + "/w", Fake{"Ours (TD, auto)", "Goal Maze", 0.5, 0.1}));
  const auto rw = w.result();
  CHECK(rw.method == "Ours (TD, auto)");
  CHECK(rw.source == "runs/x");
  CHECK(rw.runs == 20);
  CHECK(rw.scored_by_window);
  CHECK(rw.score.mean == Approx(0.5));   // success_mean
  CHECK(rw.plain.mean == Approx(0.25));  // plain_success_mean
  CHECK(rw.plain.std == Approx(0.02));
  CHECK(rw.paper_score().mean == Approx(0.5));
  const auto rp = eval::read_summary(write_summary(root + "/p", Fake{"RL oracle", "Goal Maze", 0.4, 0.1, "plain"})).result();
  CHECK_FALSE(rp.scored_by_window);
  CHECK(rp.score.mean == Approx(0.65));  // the window score as stored
  CHECK(rp.paper_score().mean == Approx(0.4));
}

TEST_CASE("report --paper main: the paper's rows, columns and averages, ours beside them, extras marked") {
  const std::string root = temp_root("main");
  write_summary(root + "/gm", {"Ours (TD, auto)", "Goal Maze", 0.6, 0.05});
  write_summary(root + "/wm", {"Ours (TD, auto)", "Watermaze", 0.5, 0.1, "window", "watermaze"});
  write_summary(root + "/ip", {"Ours (TD, auto)", "Irreversible Path", 0.25, 0.05, "window", "irreversible_path"});
  write_summary(root + "/mine", {"Mine", "Goal Maze", 0.1, 0.01});
  write_summary(root + "/obs", {"RL oracle", "Goal Maze (obstructed)", 0.3, 0.0, "plain"});
  const auto t = eval::build_table(read_all({root}), "main");
  REQUIRE(t.rows.size() == 11);  // the paper's 10, then Mine
  CHECK(t.rows[0] == "Ours (TD, auto)");
  CHECK(t.rows[9] == "Curriculum RL oracle");
  CHECK(t.rows[10] == "Mine");
  CHECK(t.extra_row[10]);
  REQUIRE(t.columns ==
          std::vector<std::string>{"Goal Maze", "Watermaze", "Irreversible Path", "Average", "Goal Maze (obstructed)"});
  CHECK(t.cells[0][3].score.mean == Approx(0.45));
  const std::string md = eval::table_markdown(t);
  INFO(md);
  CHECK_THAT(md, Catch::Contains(
                     "| Method | Goal Maze | Watermaze | Irreversible Path | Average | Goal Maze (obstructed) † |"));
  CHECK_THAT(md, Catch::Contains("| Ours (TD, auto) | 60.0 ± 5.0 (paper: n/a (figure)) | 50.0 ± 10.0 (paper: n/a "
                                 "(figure)) | 25.0 ± 5.0 (paper: n/a (figure)) | 45.0 (paper: 51.4) | — |"));
  CHECK_THAT(md, Catch::Contains("| DT (SD) | — (paper: n/a (figure)) | — (paper: n/a (figure)) | — (paper: n/a "
                                 "(figure)) | — (paper: 11.7) | — |"));
  CHECK_THAT(md, Catch::Contains("| RL oracle | — (paper: n/a (figure)) | — (paper: n/a (figure)) | — (paper: n/a "
                                 "(figure)) | — (paper: 40.6) | 30.0 ± 0.0 |"));
  CHECK_THAT(md, Catch::Contains("| Mine † | 10.0 ± 1.0 | — | — | — | — |"));
  CHECK_THAT(md, Catch::Contains("(paper: 50.6)"));
  CHECK_THAT(md, Catch::Contains("† ours only"));

  // The chart: one bar per row and column, the paper's averages as markers.
  const auto chart = eval::table_chart(t);
  REQUIRE(chart.groups.size() == 5);
  REQUIRE(chart.series.size() == 11);
  CHECK(chart.series[0].value[0] == Approx(0.6));
  CHECK(chart.series[0].reference[3] == Approx(0.514));
  CHECK(std::isnan(chart.series[0].reference[0]));  // figure only
  CHECK(std::isnan(chart.series[1].value[0]));
}

TEST_CASE("report --paper: generalisation, robomimic, ablation and robomimic_curricula numbers in their cells") {
  const std::string root = temp_root("paper");
  write_summary(root + "/lift", {"Ours", "Lift", 0.98, 0.04, "plain", "lift", "manip", 5});
  write_summary(root + "/cql", {"CQL", "Can", 0.0, 0.0, "plain", "can", "manip", 10});
  const auto s = read_all({root});
  {
    const std::string md = eval::table_markdown(eval::build_table(s, "robomimic"));
    INFO(md);
    CHECK_THAT(md, Catch::Contains("| Method | Lift | Can |"));
    CHECK_THAT(md, Catch::Contains("| Ours | 98.0 ± 4.0 (paper: 100.0 ± 0.0) | — (paper: 100.0 ± 0.0) |"));
    CHECK_THAT(md, Catch::Contains("| BC-RNN | — (paper: 100.0 ± 0.0) | — (paper: 96.0 ± 1.6) |"));
    CHECK_THAT(md, Catch::Contains("| BCQ | — (paper: 93.3 ± 0.9) | — (paper: 77.3 ± 6.8) |"));
    CHECK_THAT(md, Catch::Contains("| CQL | — (paper: 11.3 ± 9.3) | 0.0 ± 0.0 (paper: 0.0 ± 0.0) |"));
    CHECK_THAT(md, Catch::Contains("2 summaries of 5 to 10 runs each"));
  }
  {
    const std::string md = eval::table_markdown(eval::build_table(s, "ablation"));
    INFO(md);
    CHECK_THAT(md, Catch::Contains("| Method | Goal Maze | Watermaze | Irreversible Path | Lift | Can |"));
    CHECK_THAT(md, Catch::Contains("| Ours | — (paper: 65.2 ± 6.7) | — (paper: 50.9 ± 6.6) | — (paper: 38.2 ± 7.0) | "
                                   "98.0 ± 4.0 (paper: 100.0 ± 0.0) | — (paper: 100.0 ± 0.0) |"));
    CHECK_THAT(md,
               Catch::Contains("| Ours w/o cross-episodic attention | — (paper: 35.0 ± 7.1) | — (paper: 20.0 ± 2.5) "
                               "| — (paper: 3.8 ± 4.9) | — (paper: 75.9 ± 12.3) | — (paper: 99.3 ± 0.9) |"));
    CHECK_THAT(md, Catch::Contains("| CQL † | — | — | — | — | 0.0 ± 0.0 |"));
  }
  {
    const std::string md = eval::table_markdown(eval::build_table(s, "robomimic_curricula"));
    INFO(md);
    CHECK_THAT(md, Catch::Contains("| Method | Lift | Can | Average |"));
    CHECK_THAT(md, Catch::Contains("| Expertise-based curriculum | — (paper: 100.0 ± 0.0) | — (paper: 100.0 ± 0.0) | — "
                                   "(paper: 100.0) |"));
    CHECK_THAT(md, Catch::Contains("| Learning-progress-based curriculum | — (paper: 32.0 ± 17.0) | — (paper: 30.0 ± "
                                   "2.8) | — (paper: 31.0) |"));
    CHECK_THAT(md, Catch::Contains("| CQL | — (paper: 2.7 ± 0.9) | 0.0 ± 0.0 (paper: 0.0 ± 0.0) | — (paper: 1.4) |"));
  }
  {
    const auto t = eval::build_table(s, "generalisation");
    const std::string md = eval::table_markdown(t);
    INFO(md);
    CHECK_THAT(md, Catch::Contains("| Method | Goal Maze (obstructed) | Irreversible Path (difficulty 1.0) | Goal Maze "
                                   "(action repeat 2) | Watermaze (action repeat 2) | Irreversible Path (action repeat "
                                   "2) | Average | Can † | Lift † |"));  // extras in the order found: cql/ before lift/
    const std::vector<std::string> averages{"39.6", "27.8", "31.8", "13.6", "39.4", "29.2", "18.1", "30.0", "37.6"};
    for (size_t r = 0; r < averages.size(); ++r) CHECK(t.cells[r][5].paper.text() == averages[r]);
    CHECK(t.rows[0] == "Ours (TD)");
  }
}

TEST_CASE("report --paper granularity: values relative to Fine in the same column") {
  const std::string root = temp_root("granularity");
  const std::vector<std::pair<std::string, std::string>> tasks{
      {"goal_maze", "Goal Maze"}, {"watermaze", "Watermaze"}, {"irreversible_path", "Irreversible Path"}};
  const double fine[] = {0.6, 0.5, 0.4}, medium[] = {0.3, 0.5, 0.2};
  for (int k = 0; k < 3; ++k) {
    write_summary(root + "/fine_" + tasks[k].first, {"Fine", tasks[k].second, fine[k], 0.06, "window", tasks[k].first});
    write_summary(root + "/medium_" + tasks[k].first,
                  {"Medium", tasks[k].second, medium[k], 0.03, "window", tasks[k].first});
  }
  write_summary(root + "/coarse", {"Coarse", "Goal Maze", 0.12, 0.0});
  const auto t = eval::build_table(read_all({root}), "granularity");
  REQUIRE(t.rows == std::vector<std::string>{"Fine", "Medium", "Coarse"});
  REQUIRE(t.relative);
  CHECK(t.cells[0][0].relative == Approx(1.0));
  CHECK(t.cells[1][0].relative == Approx(0.5));
  CHECK(t.cells[1][0].relative_std == Approx(0.05));
  CHECK(t.cells[1][1].relative == Approx(1.0));
  CHECK(t.cells[1][2].relative == Approx(0.5));
  CHECK(t.cells[1][3].relative == Approx(2.0 / 3));  // Average: the mean of the ratios
  CHECK(t.cells[1][3].score.mean == Approx(1.0 / 3));
  CHECK(t.cells[2][0].relative == Approx(0.2));
  CHECK_FALSE(t.cells[2][3].present);
  const std::string md = eval::table_markdown(t);
  INFO(md);
  CHECK_THAT(md, Catch::Contains("| Medium | 0.50 (30.0 ± 3.0) (paper: n/a (figure)) | 1.00 (50.0 ± 3.0) (paper: n/a "
                                 "(figure)) | 0.50 (20.0 ± 3.0) (paper: n/a (figure)) | 0.67 (33.3) (paper: n/a "
                                 "(figure)) |"));
  CHECK_THAT(md, Catch::Contains("| Coarse | 0.20 (12.0 ± 0.0) (paper: n/a (figure)) | — (paper: n/a (figure)) |"));
  CHECK_THAT(md, Catch::Contains("relative to the row 'Fine'"));
  const auto chart = eval::table_chart(t);
  CHECK_FALSE(chart.percent);
  CHECK(chart.series[1].value[0] == Approx(0.5));

  // A column with results but no Fine is an error naming the reference row and the column.
  write_summary(root + "/medium_extra", {"Medium", "Goal Maze (obstructed)", 0.3, 0.0});
  const std::string e = input_error([&] { eval::build_table(read_all({root}), "granularity"); });
  CHECK_THAT(e, Catch::Contains("reference row 'Fine', column 'Goal Maze (obstructed)'") &&
                    Catch::Contains("results in this column: 'Medium'"));
}

TEST_CASE("report --paper context: rows Context <N> sorted by N, relative to Ours (TD, auto)") {
  const std::string root = temp_root("context");
  write_summary(root + "/ref_gm", {"Ours (TD, auto)", "Goal Maze", 0.8, 0.1});
  write_summary(root + "/ref_wm", {"Ours (TD, auto)", "Watermaze", 0.4, 0.1, "window", "watermaze"});
  write_summary(root + "/c100_gm", {"Context 100", "Goal Maze", 0.4, 0.08});
  write_summary(root + "/c100_wm", {"Context 100", "Watermaze", 0.5, 0.04, "window", "watermaze"});
  write_summary(root + "/c25_gm", {"Context 25", "Goal Maze", 0.6, 0.0});
  const auto t = eval::build_table(read_all({root}), "context");
  REQUIRE(t.rows == std::vector<std::string>{"Context 25", "Context 100"});  // the reference is not a row
  REQUIRE(t.columns == std::vector<std::string>{"Goal Maze", "Watermaze", "Irreversible Path"});
  CHECK(t.cells[0][0].relative == Approx(0.75));
  CHECK(t.cells[1][0].relative == Approx(0.5));
  CHECK(t.cells[1][0].relative_std == Approx(0.1));
  CHECK(t.cells[1][1].relative == Approx(1.25));
  const std::string md = eval::table_markdown(t);
  INFO(md);
  CHECK_THAT(md, Catch::Contains("| Context 25 | 0.75 (60.0 ± 0.0) (paper: n/a (figure)) | — (paper: n/a (figure)) |"));
  CHECK_THAT(md, Catch::Contains("| Context 100 | 0.50 (40.0 ± 8.0) (paper: n/a (figure)) | 1.25 (50.0 ± 4.0)"));
  CHECK_THAT(md, Catch::Contains("Reference 'Ours (TD, auto)': Goal Maze 80.0 ± 10.0, Watermaze 40.0 ± 10.0, "
                                 "Irreversible Path —."));
  // Ratios above 1 widen the chart's axis.
  CHECK(eval::table_chart(t).series[1].value[1] == Approx(1.25));

  write_summary(root + "/c50_ip", {"Context 50", "Irreversible Path", 0.1, 0.0, "window", "irreversible_path"});
  const std::string e = input_error([&] { eval::build_table(read_all({root}), "context"); });
  CHECK_THAT(e, Catch::Contains("reference row 'Ours (TD, auto)', column 'Irreversible Path'") &&
                    Catch::Contains("'Context 50'"));
}

TEST_CASE("report: two summaries for one cell name both files, an unknown table lists the names") {
  const std::string root = temp_root("errors");
  const std::string a = write_summary(root + "/a", {"Ours", "Goal Maze", 0.5, 0.1});
  const std::string b = write_summary(root + "/b", {"Ours", "Goal Maze", 0.4, 0.1});
  const auto s = read_all({root});
  const std::string e = input_error([&] { eval::build_table(s, ""); });
  CHECK_THAT(e, Catch::Contains(a) && Catch::Contains(b) && Catch::Contains("('Ours', 'Goal Maze')"));
  const std::string u = input_error([&] { eval::build_table({s[0]}, "mian"); });
  CHECK_THAT(u, Catch::Contains("--paper") &&
                    Catch::Contains("main, generalisation, robomimic, ablation, granularity, context, "
                                    "robomimic_curricula") &&
                    Catch::Contains("'mian'"));
}

TEST_CASE("report: older summaries without setting or paper_rule, and bad fields") {
  const std::string root = temp_root("old");
  fs::create_directories(root + "/maze");
  fs::create_directories(root + "/lift");
  fs::create_directories(root + "/lift_window");
  // No setting, no paper_rule / paper_score: maze -> window score, the task's display name.
  std::ofstream(root + "/maze/summary.json")
      << "{\"method\": \"Ours\", \"task\": \"irreversible_path\", \"runs\": 20, \"success_mean\": 0.4, "
         "\"success_std\": 0.1, \"plain_success_mean\": 0.2, \"plain_success_std\": 0.05}\n";
  // No suite either: Lift is manip -> plain success.
  std::ofstream(root + "/lift/summary.json")
      << "{\"method\": \"Ours\", \"task\": \"lift\", \"runs\": 5, \"success_mean\": 1.0, \"success_std\": 0.0, "
         "\"plain_success_mean\": 0.9, \"plain_success_std\": 0.1}\n";
  // A CEC summary on Can from before the fix said window: manip is plain whatever it says.
  std::ofstream(root + "/lift_window/summary.json")
      << "{\"method\": \"Ours\", \"suite\": \"manip\", \"task\": \"can\", \"runs\": 10, \"success_mean\": 1.0, "
         "\"success_std\": 0.0, \"plain_success_mean\": 0.8, \"plain_success_std\": 0.2, \"paper_rule\": \"window\", "
         "\"paper_score_mean\": 1.0, \"paper_score_std\": 0.0}\n";
  const auto maze = eval::read_summary(root + "/maze/summary.json");
  CHECK(maze.setting == "Irreversible Path");
  CHECK(maze.rule == "window");
  CHECK(maze.score.mean == Approx(0.4));
  const auto lift = eval::read_summary(root + "/lift/summary.json");
  CHECK(lift.setting == "Lift");
  CHECK(lift.suite == "manip");
  CHECK(lift.rule == "plain");
  CHECK(lift.score.mean == Approx(0.9));
  const auto can = eval::read_summary(root + "/lift_window/summary.json");
  CHECK(can.setting == "Can");
  CHECK(can.rule == "plain");
  CHECK(can.score.mean == Approx(0.8));
  CHECK(can.score.std == Approx(0.2));
  CHECK(eval::task_display_name("goal_maze") == "Goal Maze");
  CHECK(eval::task_display_name("watermaze") == "Watermaze");
  CHECK(eval::task_display_name("other_task") == "other_task");

  const auto bad = [&](const std::string& json) {
    fs::create_directories(root + "/bad");
    std::ofstream(root + "/bad/summary.json") << json;
    return input_error([&] { eval::read_summary(root + "/bad/summary.json"); });
  };
  const std::string file = root + "/bad/summary.json";
  CHECK_THAT(bad("{\"method\": \"M\", \"task\": \"lift\", \"runs\": 5, \"success_mean\": 1, \"success_std\": 0}"),
             Catch::Contains(file + ": plain_success_mean: expected a number in [0, 1] (the plain success rate") &&
                 Catch::Contains("found no such key"));
  CHECK_THAT(bad("{\"method\": \"M\", \"task\": \"goal_maze\", \"runs\": \"20\"}"),
             Catch::Contains(file + ": runs: expected an integer >= 1, found the string \"20\""));
  CHECK_THAT(bad("{\"task\": \"goal_maze\"}"), Catch::Contains(file + ": method: expected a non-empty string"));
  CHECK_THAT(bad("{\"method\": \"M\", \"task\": \"goal_maze\", \"runs\": 2, \"success_mean\": null, "
                 "\"success_std\": 0}"),
             Catch::Contains("success_mean: expected a number in [0, 1]") && Catch::Contains("found null"));
  CHECK_THAT(bad("{\"method\": \"M\", \"task\": \"goal_maze\", \"runs\": 2, \"paper_rule\": \"best\"}"),
             Catch::Contains("paper_rule: expected one of: window, plain, found the string \"best\""));
  CHECK_THAT(bad("{\"method\": \"M\", \"method\": \"N\"}"), Catch::Contains("each key once"));
  // Syntax errors as nlohmann/json finds them: the byte it stopped at, what it expected there.
  CHECK_THAT(bad("{\"method\": \"M\" \"task\": 1}"),
             Catch::Contains(file + ": JSON at byte 20: expected '}', found string literal (syntax error while parsing object)"));
  CHECK_THAT(bad("{\"method\": \"M\"} x"), Catch::Contains("JSON at byte 16: expected end of input"));
  CHECK_THAT(bad("{\"method\": \"M\xff\"}"), Catch::Contains("JSON at byte") && Catch::Contains("UTF-8"));
  CHECK_THAT(bad("[1, 2]"), Catch::Contains("expected '{' (a JSON object), found a JSON array"));
  CHECK_THAT(bad("{\"method\": {\"a\": 1}}"), Catch::Contains("nested objects"));
  CHECK_THAT(bad(""), Catch::Contains("'{' (a JSON object)") && Catch::Contains("the end of the file"));
  // Escapes are decoded.
  const auto m = eval::parse_flat_json_object("{\"a\": \"x\\\"y\\u00e9\\n\", \"b\": [1, 2.5e-1, true, null]}", "t");
  CHECK(m.at("a").text == "x\"y\xc3\xa9\n");
  CHECK(m.at("b").kind == eval::JsonValue::Kind::Array);
}

TEST_CASE("report: the recursive search takes evaluation folders and never enters step_<N>/") {
  const std::string root = temp_root("search");
  write_summary(root + "/b/c", {"B", "Goal Maze", 0.5, 0.1});
  write_summary(root + "/a", {"A", "Goal Maze", 0.5, 0.1});
  // An --all-checkpoints evaluation: its summary is the selected checkpoint's.
  write_summary(root + "/allck", {"All", "Goal Maze", 0.5, 0.1});
  write_summary(root + "/allck/step_10", {"All @ step 10", "Goal Maze", 0.5, 0.1});
  // An interrupted one has only per-checkpoint summaries: none of them is a result.
  write_summary(root + "/interrupted/step_5", {"I @ step 5", "Goal Maze", 0.5, 0.1});
  // A folder merely named like a step is searched.
  write_summary(root + "/step_x", {"S", "Goal Maze", 0.5, 0.1});
  const auto found = eval::find_summaries({root, root + "/a"});  // a twice: listed once
  REQUIRE(found == std::vector<std::string>{root + "/a/summary.json", root + "/allck/summary.json",
                                            root + "/b/c/summary.json", root + "/step_x/summary.json"});
  CHECK(eval::find_summaries({root + "/b/c/summary.json"}).size() == 1);
  CHECK_THAT(input_error([&] { eval::find_summaries({root + "/nope"}); }),
             Catch::Contains("RUN_DIRS") && Catch::Contains("no such folder"));
  CHECK_THAT(input_error([&] { eval::find_summaries({root + "/interrupted"}); }),
             Catch::Contains(root + "/interrupted: summary.json: expected at least one evaluation summary"));
}

TEST_CASE("grouped bar chart: size from the layout, bars, std error bars and markers in its script") {
  const std::string root = temp_root("chart");
  // 4 groups of 3 bars: 120 + 4 * (max(3 * 18, 60) + 40) = 520 -> at least 640 wide;
  // 420 + 20 * (3 series + the marker) = 500 high.
  const auto size = eval::grouped_bar_chart_size(4, 3, true);
  CHECK(size.width == 640);
  CHECK(size.height == 500);
  CHECK(eval::grouped_bar_chart_size(10, 10, false).width == 120 + 10 * (180 + 40));
  CHECK(eval::grouped_bar_chart_size(6, 1, false).width == 120 + 6 * (60 + 40));
  eval::GroupedBarChart c;
  c.title = "t";
  c.groups = {"a", "b"};
  c.series = {{"full", {1.0, std::nan("")}, {0.0, 0.0}, {}}, {"half", {0.5, 0.5}, {0.1, 0.0}, {0.25, std::nan("")}}};
  eval::write_grouped_bar_chart(c, root + "/c.png");
  const cv::Mat img = cv::imread(root + "/c.png");
  REQUIRE(!img.empty());
  const auto expected = eval::grouped_bar_chart_size(2, 2, true);
  CHECK(img.cols == expected.width);
  CHECK(img.rows == expected.height);
  // Series 0 has a bar in group 0 only (at x = 0 - 0.2), series 1 in both, one std error bar, and
  // the paper's marker at 25 % in group 0.
  const std::string gp = core::read_text(root + "/c.gp");
  CHECK_THAT(gp, Catch::Contains("$bars0 << EOD\n# full: x value value+error\n-0.2 100 100\nEOD"));
  CHECK_THAT(gp, Catch::Contains("$bars1 << EOD\n# half: x value value+error\n0.2 50 60\n1.2 50 50\nEOD"));
  CHECK_THAT(gp, Catch::Contains("$err1 << EOD\n# half: x value error (std)\n0.2 50 10\nEOD"));
  CHECK_THAT(gp, Catch::Contains("0.2 25\n"));
  CHECK_THAT(gp, !Catch::Contains("$err0"));
  // Ratio tables: an axis up to the next 0.5 above the bars, a line at 1.
  c.percent = false;
  c.series[0].value = {1.7, 0.2};
  eval::write_grouped_bar_chart(c, root + "/r.png");
  const std::string ratio = core::read_text(root + "/r.gp");
  CHECK_THAT(ratio, Catch::Contains("set yrange [0:2]"));
  CHECK_THAT(ratio, Catch::Contains("set arrow from graph 0, first 1 to graph 1, first 1"));
}

TEST_CASE("cec report: the binary prints the paper's table and writes report.md and a PNG", "[cli]") {
  const std::string root = temp_root("cli");
  write_summary(root + "/evals/lift", {"Ours", "Lift", 0.98, 0.04, "plain", "lift", "manip", 5});
  write_summary(root + "/evals/can", {"BC-RNN", "Can", 0.9, 0.05, "plain", "can", "manip", 10});
  write_summary(root + "/more/cql", {"CQL", "Lift", 0.1, 0.05, "plain", "lift", "manip", 5});
  const auto r = test::cec_cli("report " + root + "/evals " + root + "/more --paper robomimic --out " + root + "/out");
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("| Ours | 98.0 ± 4.0 (paper: 100.0 ± 0.0) | — (paper: 100.0 ± 0.0) |"));
  CHECK_THAT(r.output, Catch::Contains("| BC-RNN | — (paper: 100.0 ± 0.0) | 90.0 ± 5.0 (paper: 96.0 ± 1.6) |"));
  CHECK_THAT(r.output, Catch::Contains("| CQL | 10.0 ± 5.0 (paper: 11.3 ± 9.3) | — (paper: 0.0 ± 0.0) |"));
  CHECK_THAT(core::read_text(root + "/out/report.md"), Catch::Contains("| BCQ | — (paper: 93.3 ± 0.9) |"));
  const cv::Mat img = cv::imread(root + "/out/report.png");
  REQUIRE(!img.empty());
  const auto size = eval::grouped_bar_chart_size(2, 4, true);
  CHECK(img.cols == size.width);
  CHECK(img.rows == size.height);

  const auto unknown = test::cec_cli("report " + root + "/evals --paper nope");
  CHECK(unknown.code != 0);
  CHECK_THAT(unknown.output, Catch::Contains("--paper: expected one of: main, generalisation, robomimic"));
  const auto none = test::cec_cli("report " + root + "/nothing_here");
  CHECK(none.code != 0);
  CHECK_THAT(none.output, Catch::Contains("no such folder"));
  const auto help = test::cec_cli("report --help");
  CHECK_THAT(help.output, Catch::Contains("cec report RUN_DIRS... [--paper TABLE] [--out DIR]"));

  // --rename (repeatable) reads a row under another name: the ablation table's maze "Ours".
  write_summary(root + "/abl/td", {"Ours (TD, fixed)", "Goal Maze", 0.6, 0.1});
  write_summary(root + "/abl/td_no", {"Ours (TD) w/o cross-episodic attention", "Goal Maze", 0.3, 0.1});
  const auto renamed = test::cec_cli("report " + root + "/abl --paper ablation --rename 'Ours (TD, fixed)=Ours' "
                                     "--rename 'Ours (TD) w/o cross-episodic attention=Ours w/o cross-episodic attention'");
  INFO(renamed.output);
  CHECK(renamed.code == 0);
  CHECK_THAT(renamed.output, Catch::Contains("| Ours | 60.0 ± 10.0 (paper: 65.2 ± 6.7) |"));
  CHECK_THAT(renamed.output, Catch::Contains("| Ours w/o cross-episodic attention | 30.0 ± 10.0 (paper: 35.0 ± 7.1) |"));
  const auto bad_rename = test::cec_cli("report " + root + "/abl --rename Ours");
  CHECK(bad_rename.code != 0);
  CHECK_THAT(bad_rename.output, Catch::Contains("--rename: expected OLD=NEW"));
}

TEST_CASE("cec report averages a row's training seeds with a t-interval, one seed twice is refused") {
  const std::string root = temp_root("seeds");
  auto seeded = [&](const std::string& dir, double mean, int seed) {
    const std::string file = write_summary(dir, {"Ours", "Goal Maze", mean, 0.1});
    std::string text = core::read_text(file);
    text.insert(text.rfind('}'), ", \"training_seed\": " + std::to_string(seed));
    std::ofstream(file) << text;
  };
  seeded(root + "/s0", 0.5, 0);
  seeded(root + "/s1", 0.6, 1);
  seeded(root + "/s2", 0.7, 2);
  CHECK(eval::read_summary(root + "/s2/summary.json").training_seed == 2);
  const auto t = eval::build_table(read_all({root}), "");
  REQUIRE(t.rows == std::vector<std::string>{"Ours"});
  const auto& cell = t.cells[0][0];
  CHECK(cell.seeds == 3);
  // 0.5 0.6 0.7: mean 0.6, half width 4.3027 * 0.1 / sqrt(3) = 0.2484 (cec/eval/seed_stats.h).
  CHECK(cell.score.mean == Approx(0.6));
  CHECK(cell.lo == Approx(0.6 - 0.248417).epsilon(1e-4));
  CHECK(cell.hi == Approx(0.6 + 0.248417).epsilon(1e-4));
  CHECK_THAT(eval::table_markdown(t), Catch::Contains("| Ours | 60.0 [35.2, 84.8] (3 seeds) |") &&
                                          Catch::Contains("95% Student-t interval over seeds"));
  // A second summary of seed 1, or one without a seed beside seeded ones: which cell is meant is unclear.
  seeded(root + "/s1_again", 0.9, 1);
  REQUIRE_THROWS_WITH(eval::build_table(read_all({root}), ""),
                      Catch::Contains("training seed 1") && Catch::Contains("one per training seed"));
  fs::remove_all(root + "/s1_again");
  write_summary(root + "/unseeded", {"Ours", "Goal Maze", 0.9, 0.1});
  REQUIRE_THROWS_WITH(eval::build_table(read_all({root}), ""), Catch::Contains("a second summary"));
}

TEST_CASE("cec report pairs each Ours row with its ablations by training seed (hand-computed intervals)", "[cli]") {
  const std::string root = temp_root("paired");
  auto seeded = [&](const std::string& dir, const std::string& method, double mean, int seed) {
    const std::string file = write_summary(dir, {method, "Lift", mean, 0.1});
    std::string text = core::read_text(file);
    text.insert(text.rfind('}'), ", \"training_seed\": " + std::to_string(seed));
    std::ofstream(file) << text;
  };
  const std::string abl = "Ours w/o cross-episodic attention";
  const double ours[] = {0.5, 0.6, 0.7}, wiped[] = {0.4, 0.4, 0.6};
  for (int s = 0; s < 3; ++s) {
    seeded(root + "/ours" + std::to_string(s), "Ours", ours[s], s);
    seeded(root + "/abl" + std::to_string(s), abl, wiped[s], s);
  }
  // The kept protocol only has seeds 0 and 1: not the same seeds as Ours, so not paired.
  seeded(root + "/kept0", abl + ", memory kept", 0.5, 0);
  seeded(root + "/kept1", abl + ", memory kept", 0.5, 1);
  const auto t = eval::build_table(read_all({root}), "");
  const std::string md = eval::paired_markdown(t);
  INFO(md);
  // Differences 0.1 0.2 0.1: mean 0.1333, sd 0.05774, half width 4.3027 * 0.05774 / sqrt(3) = 0.1434
  // -> [-1.0, 27.7] points; plain success is half the score in these summaries: +6.7 [-0.5, 13.8].
  CHECK_THAT(md, Catch::Contains("| Lift | Ours − Ours w/o cross-episodic attention | +13.3 [-1.0, 27.7] | "
                                 "+6.7 [-0.5, 13.8] | 3 |"));
  CHECK_THAT(md, Catch::Contains("Lift: Ours and Ours w/o cross-episodic attention, memory kept were not trained on "
                                 "the same seeds (not paired)"));
  const auto r = test::cec_cli("report " + root);
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("| Lift | Ours − Ours w/o cross-episodic attention | +13.3 [-1.0, 27.7]"));
  // One seed per row: nothing to pair, no section.
  const std::string single = temp_root("paired_single");
  write_summary(single + "/a", {"Ours", "Lift", 0.5, 0.1});
  write_summary(single + "/b", {abl, "Lift", 0.4, 0.1});
  CHECK(eval::paired_markdown(eval::build_table(read_all({single}), "")).empty());
}

TEST_CASE("the paper's numbers in cec/eval/paper_tables.cpp equal the paper's tables as typed in its own layout") {
  // tests/eval/data/paper_tables.txt: typed from the paper's tables, in the paper's orientation and
  // names; here mapped onto ours. Tables whose paper rows are tasks are transposed.
  const std::map<std::string, std::string> name{
      {"Ours (Task Difficulty), Auto", "Ours (TD, auto)"},   {"Ours (Task Difficulty), Fixed", "Ours (TD, fixed)"},
      {"Ours (Task Difficulty)", "Ours (TD)"},               {"Ours (Learning Progress)", "Ours (LP)"},
      {"DT (Mixed Difficulty)", "DT (MD)"},                  {"DT (Single Difficulty)", "DT (SD)"},
      {"AT (Mixed Difficulty)", "AT (MD)"},                  {"AT (Single Difficulty)", "AT (SD)"},
      {"BC w/ Expert Data", "BC w/ expert data"},            {"RL (Oracle)", "RL oracle"},
      {"Curriculum RL (Oracle)", "Curriculum RL oracle"},    {"Ours w/o Cross-Episodic Attention", "Ours w/o cross-episodic attention"},
      {"Expertise-Based Curriculum", "Expertise-based curriculum"},
      {"Learning-Progress-Based Curriculum", "Learning-progress-based curriculum"}};
  auto ours = [&](const std::string& s) {
    const auto it = name.find(s);
    return it == name.end() ? s : it->second;
  };
  auto split = [](const std::string& line) {
    std::vector<std::string> out;
    size_t start = 0;
    while (true) {
      const size_t bar = line.find(" | ", start);
      out.push_back(line.substr(start, bar == std::string::npos ? std::string::npos : bar - start));
      if (bar == std::string::npos) return out;
      start = bar + 3;
    }
  };
  std::ifstream in(std::string(CEC_SOURCE_DIR) + "/tests/eval/data/paper_tables.txt");
  REQUIRE(in);
  std::string line, section;
  std::vector<std::string> header;
  int compared = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.size() - 2);
      header.clear();
      continue;
    }
    const auto fields = split(line);
    if (header.empty()) {
      header = fields;
      continue;
    }
    const bool averages = section.find(" averages") != std::string::npos;
    const std::string table_name = averages ? section.substr(0, section.find(' ')) : section;
    const auto& table = eval::find_paper_table(table_name);
    const bool tasks_are_rows = section == "robomimic" || section == "robomimic_curricula";
    for (size_t i = averages ? 0 : 1; i < fields.size(); ++i) {
      std::string row = averages ? ours(header[i]) : ours(fields[0]);
      std::string column = averages ? "Average" : header[i];
      if (tasks_are_rows) std::swap(row, column);
      row = ours(row);
      const auto r = std::find(table.rows.begin(), table.rows.end(), row);
      const auto c = std::find(table.columns.begin(), table.columns.end(), column);
      INFO(section << ": row '" << row << "', column '" << column << "', paper '" << fields[i] << "'");
      REQUIRE(r != table.rows.end());
      REQUIRE(c != table.columns.end());
      const auto& n = table.numbers[r - table.rows.begin()][c - table.columns.begin()];
      const auto pm = fields[i].find(" ± ");
      CHECK(n.mean == std::stod(fields[i].substr(0, pm)));
      if (pm == std::string::npos) {
        CHECK(n.kind == eval::PaperNumber::Kind::Mean);
      } else {
        CHECK(n.kind == eval::PaperNumber::Kind::MeanStd);
        CHECK(n.std == std::stod(fields[i].substr(pm + 4)));  // "±" is two bytes in UTF-8
      }
      ++compared;
    }
  }
  CHECK(compared == 8 + 10 + 6 + 10 + 9);
}
