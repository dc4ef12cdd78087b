// The maze experiment runner's plan (cec/experiment/maze_experiment.h): what a config trains and
// evaluates, checked before anything runs. The stages themselves run end to end in
// reproduce:smoke (tests/reproduce/smoke_test.sh).
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/yaml_bind.h"
#include "cec/baselines/method_registry.h"
#include "cec/experiment/maze_experiment.h"
#include "cli_run.h"
#include "test_paths.h"

using namespace cec;
using experiment::MazeExperimentConfig;
using experiment::plan_maze_experiment;

namespace {
std::vector<std::string> job_names(const experiment::ExperimentPlan& p) {
  std::vector<std::string> names;
  for (const auto& j : p.replicates.at(0).jobs) names.push_back(j.name);
  return names;
}
const experiment::TrainingJob& job(const experiment::Replicate& r, const std::string& name) {
  for (const auto& j : r.jobs)
    if (j.name == name) return j;
  FAIL("no job " << name);
  throw;
}
MazeExperimentConfig with_baselines() {
  MazeExperimentConfig c;
  c.dt_config = std::string(CEC_SOURCE_DIR) + "/scripts/configs/train_dt_goal_maze_md.yaml";
  c.at_config = std::string(CEC_SOURCE_DIR) + "/scripts/configs/train_at_goal_maze_md.yaml";
  return c;
}
}  // namespace

TEST_CASE("the default plan: the main job's nine rows, five trainings, the env's shapes and actions") {
  const auto p = plan_maze_experiment(MazeExperimentConfig{}, "test");
  CHECK(p.methods == std::vector<std::string>{"td_fixed", "lp", "td_no_cross", "td_no_cross_kept", "lp_no_cross",
                                              "lp_no_cross_kept", "bc_expert", "rl_oracle", "curriculum_rl_oracle"});
  CHECK(job_names(p) ==
        std::vector<std::string>{"cec_td", "cec_lp", "cec_td_no_cross_episodic", "cec_lp_no_cross_episodic", "bc_expert"});
  // The policy reads what the env at the test level emits (a second, independent env here).
  envs::maze::MazeEnvOptions env = p.config.env;
  env.difficulty = p.config.test_difficulty;
  const auto probe = envs::maze::make_env(env, "test env");
  REQUIRE(p.config.policy.observations().size() == 1);
  CHECK(p.config.policy.observations()[0].shape == probe->spec().observations[probe->spec().field("symbolic")].shape);
  CHECK(p.n_actions == probe->spec().action.num_actions);
  CHECK(p.config.policy.categorical().n_actions() == p.n_actions);
  CHECK(p.horizon == 60);
  // Source agents: PPO at the test level, curriculum PPO over the train levels then the test level.
  const auto& r0 = p.replicates.at(0);
  CHECK(r0.lp.levels.empty());
  CHECK(r0.lp.total_frames == 300000);
  CHECK(r0.td.levels == std::vector<double>{2, 3, 4});
  CHECK(r0.td.frames_per_level == std::vector<int64_t>{120000, 120000, 120000});
  CHECK(r0.td.seed == r0.lp.seed + 1);
  CHECK_THAT(experiment::describe_plan(p),
             Catch::Contains("test: valid.") && Catch::Contains("ppo_td (levels 2 3 4)") &&
                 Catch::Contains("Layout release, seeds 0 1 2") &&
                 Catch::Contains("Training runs: cec_td cec_lp cec_td_no_cross_episodic") &&
                 Catch::Contains("9 main rows, 0 probes, 0 variants"));
}

TEST_CASE("training seeds: one replicate per seed, in its own folder, every seed moved by 1000 per seed") {
  MazeExperimentConfig c;
  c.out = "runs/x";
  c.seeds = {0, 2};
  c.ppo.seed = 7;
  c.train.seed = 3;
  c.loader.seed = 5;
  c.eval.seed = 11;
  const auto p = plan_maze_experiment(c, "test");
  REQUIRE(p.replicates.size() == 2);
  const auto& a = p.replicates[0];
  const auto& b = p.replicates[1];
  CHECK(a.config.out == "runs/x/seed_0");
  CHECK(b.config.out == "runs/x/seed_2");
  CHECK(a.lp.seed == 7);
  CHECK(a.td.seed == 8);
  CHECK(b.lp.seed == 2007);
  CHECK(b.td.seed == 2008);
  CHECK(a.config.train.seed == 3);
  CHECK(b.config.train.seed == 2003);
  CHECK(b.config.loader.seed == 2005);
  CHECK(b.config.eval.seed == 2011);
  // Each replicate reads its own source agents' stores.
  CHECK(job(b, "cec_lp").data.curriculum.data_dir == "runs/x/seed_2");
  CHECK(job(b, "cec_lp").data.loader.seed == 2005);
  auto dup = c;
  dup.seeds = {1, 1};
  REQUIRE_THROWS_WITH(plan_maze_experiment(dup, "exp.yaml"), Catch::Contains("seeds") && Catch::Contains("1 twice"));
  auto none = c;
  none.seeds = {};
  REQUIRE_THROWS_WITH(plan_maze_experiment(none, "exp.yaml"), Catch::Contains("at least one training seed"));
}

TEST_CASE("sequence layouts: the release's (default) and the earlier stage bins, as the runner plans them") {
  MazeExperimentConfig c;
  c.seeds = {0};
  const auto release = plan_maze_experiment(c, "test").replicates.at(0);
  // Learning progress: ONE level of 300 episodes evenly spaced over the recording, sequences of 9
  // consecutive picks whose start is drawn so that they fit.
  const auto& lp = job(release, "cec_lp").data;
  REQUIRE(lp.curriculum.levels.size() == 1);
  CHECK(lp.curriculum.levels[0].pick == "even");
  CHECK(lp.curriculum.levels[0].count == 300);
  CHECK(lp.curriculum.levels[0].split == 1);
  CHECK(lp.curriculum.levels[0].order == "stage");
  CHECK(lp.loader.c_min == 9);
  CHECK(lp.loader.c_max == 9);
  CHECK(lp.loader.consecutive);
  CHECK_FALSE(lp.loader.clip_at_end);
  // Task difficulty: per train level 100 evenly spaced over its whole recording; one C in [1, 5]
  // for every level; consecutive picks. The ablation trains on the same data.
  const auto& td = job(release, "cec_td").data;
  REQUIRE(td.curriculum.levels.size() == 2);
  for (const auto& l : td.curriculum.levels) {
    CHECK(l.pick == "even");
    CHECK(l.count == 100);
  }
  CHECK(td.curriculum.levels[0].difficulties == std::vector<double>{2});
  CHECK(td.curriculum.levels[1].difficulties == std::vector<double>{3});
  CHECK(td.loader.c_min == 1);
  CHECK(td.loader.c_max == 5);
  CHECK(td.loader.shared_c);
  CHECK(td.loader.consecutive);
  CHECK(job(release, "cec_td_no_cross_episodic").data.curriculum.levels[0].pick == "even");
  CHECK(job(release, "cec_td_no_cross_episodic").data.loader.shared_c);

  c.layout = experiment::SequenceLayout::kStageBins;
  const auto bins = plan_maze_experiment(c, "test").replicates.at(0);
  const auto& lp_bins = job(bins, "cec_lp").data;
  CHECK(lp_bins.curriculum.levels[0].split == 9);
  CHECK(lp_bins.loader.c_max == 1);
  CHECK_FALSE(lp_bins.loader.consecutive);
  const auto& td_bins = job(bins, "cec_td").data;
  CHECK(td_bins.curriculum.levels[0].pick == "last");
  CHECK_FALSE(td_bins.loader.shared_c);
  CHECK_FALSE(td_bins.loader.consecutive);

  auto bad = c;
  bad.lp_sequence_episodes = 301;
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"), Catch::Contains("lp_sequence_episodes"));
}

TEST_CASE("methods: [all] is every method once in table order, unknown names list the allowed ones") {
  auto c = with_baselines();
  c.methods = {"lp", "all", "lp"};
  const auto p = plan_maze_experiment(c, "test");
  std::vector<std::string> all;
  for (const auto& m : experiment::method_infos())
    if (m.in_all) all.push_back(m.key);
  REQUIRE(all.size() == 14);  // the paper's ten and the two ablations under two protocols; not the diagnostics
  REQUIRE(experiment::method_infos().size() == 16);
  std::vector<std::string> want{"lp"};
  for (const auto& k : all)
    if (k != "lp") want.push_back(k);
  CHECK(p.methods == want);
  // DT and AT on the mixed- and single-difficulty data, after the CEC runs and BC.
  const auto names = job_names(p);
  CHECK(std::find(names.begin(), names.end(), "dt_md") != names.end());
  CHECK(std::find(names.begin(), names.end(), "at_sd") != names.end());
  CHECK(names.back() == "at_sd");

  c.methods = {"td_fixed", "ours"};
  REQUIRE_THROWS_WITH(plan_maze_experiment(c, "exp.yaml"), Catch::Contains("exp.yaml") && Catch::Contains("methods") &&
                                                               Catch::Contains("'ours'") && Catch::Contains("td_auto"));
  // The memory-wiped diagnostics evaluate the trained agents again: no training of their own.
  MazeExperimentConfig diag;
  diag.methods = {"td_fixed_wiped", "lp_wiped"};
  CHECK(job_names(plan_maze_experiment(diag, "test")) == std::vector<std::string>{"cec_td", "cec_lp"});
  MazeExperimentConfig no_dt;
  no_dt.methods = {"dt_md"};
  REQUIRE_THROWS_WITH(plan_maze_experiment(no_dt, "exp.yaml"), Catch::Contains("dt_config"));
  MazeExperimentConfig none;
  none.methods = {};
  REQUIRE_THROWS_WITH(plan_maze_experiment(none, "exp.yaml"), Catch::Contains("at least one method"));
}

TEST_CASE("each row of the runner's table plans exactly the training run it evaluates, PPO rows none") {
  for (const auto& m : experiment::method_infos()) {
    INFO(m.key);
    auto c = with_baselines();
    c.methods = {m.key};
    const auto names = job_names(plan_maze_experiment(c, "test"));
    if (m.kind == eval::PolicyKind::kPpo) {
      CHECK(names.empty());  // the source agents are recorded for every plan; nothing is trained for the row
      CHECK(m.run.rfind("ppo_", 0) == 0);
    } else {
      CHECK(names == std::vector<std::string>{m.run});
    }
    // The rows sequenced over the train levels are the task-difficulty models' (cec_td...); the
    // others run straight at the test level.
    CHECK((m.sequencing != eval::SequencingMode::kNone) == (m.run.rfind("cec_td", 0) == 0));
  }
  // The rows that read one run share its training: three rows of cec_td, one job.
  auto c = with_baselines();
  c.methods = {"td_auto", "td_fixed", "td_fixed_wiped"};
  CHECK(job_names(plan_maze_experiment(c, "test")) == std::vector<std::string>{"cec_td"});
  // The positive control's rows are the ones trained on learning-progress data, listed from the table.
  MazeExperimentConfig pc;
  pc.lp_source = experiment::LpSource::kExplorer;
  pc.methods = {"lp", "td_fixed"};
  REQUIRE_THROWS_WITH(plan_maze_experiment(pc, "pc.yaml"),
                      Catch::Contains("with lp_source: explorer, a list of: lp, lp_no_cross, lp_no_cross_kept, lp_wiped") &&
                          Catch::Contains("'td_fixed'"));
}

TEST_CASE("the training jobs are a table: every job is a run the rows read, planned in the table's order") {
  std::vector<std::string> table;
  for (const auto& j : experiment::job_infos()) {
    INFO(j.run);
    table.push_back(j.run);
    // Read by a row of the runner's table, a training run of the row's policy kind.
    const auto row = std::find_if(experiment::method_infos().begin(), experiment::method_infos().end(),
                                  [&](const experiment::MethodInfo& m) { return m.run == j.run; });
    REQUIRE(row != experiment::method_infos().end());
    CHECK(row->kind == eval::PolicyKind::kTrained);
    // CEC's or a registered method's.
    CHECK((j.method == models::kCecMethod || baselines::find_method(j.method) != nullptr));
    // Only CEC jobs train without cross-episodic attention (the ablations and BC).
    if (!j.cross_episodic) CHECK(j.method == models::kCecMethod);
  }
  // Every trained row's run is a job.
  for (const auto& m : experiment::method_infos())
    if (m.kind == eval::PolicyKind::kTrained)
      CHECK(std::find(table.begin(), table.end(), m.run) != table.end());
  // All rows chosen: every job once, in the table's order.
  auto c = with_baselines();
  c.methods = {"all", "td_fixed_wiped", "lp_wiped"};
  CHECK(job_names(plan_maze_experiment(c, "test")) == table);
}

TEST_CASE("task-difficulty variants: the main model itself, or one more run on a subset of the levels") {
  MazeExperimentConfig c;
  c.methods = {};
  experiment::TdVariant fine;
  fine.row = "Fine";
  experiment::TdVariant medium;
  medium.row = "Medium";
  medium.levels = {2};
  medium.episodes_per_level = 600;
  experiment::TdVariant context;
  context.row = "Context 100";
  context.context_len = 100;
  c.td_variants = {fine, medium, context};
  const auto p = plan_maze_experiment(c, "test");
  CHECK(p.replicates.at(0).variant_runs == std::vector<std::string>{"cec_td", "cec_td_medium", "cec_td_context_100"});
  CHECK(job_names(p) == std::vector<std::string>{"cec_td", "cec_td_medium", "cec_td_context_100"});
  CHECK_THAT(experiment::describe_plan(p), Catch::Contains("0 main rows, 0 probes, 3 variants, per seed"));

  auto bad_level = c;
  bad_level.td_variants[1].levels = {5};
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad_level, "exp.yaml"),
                      Catch::Contains("td_variants[1].levels") && Catch::Contains("a subset of train_levels") &&
                          Catch::Contains("5"));
  auto bad_sequencing = c;
  bad_sequencing.td_variants[0].sequencing = eval::SequencingMode::kNone;
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad_sequencing, "exp.yaml"),
                      Catch::Contains("td_variants[0].sequencing") && Catch::Contains("fixed or auto") &&
                          Catch::Contains("'none'"));
  auto no_row = c;
  no_row.td_variants[2].row.clear();
  REQUIRE_THROWS_WITH(plan_maze_experiment(no_row, "exp.yaml"), Catch::Contains("td_variants[2].row"));
}

TEST_CASE("a policy key the env does not emit is an input error naming the key") {
  MazeExperimentConfig c;
  auto obs = c.policy.observations();
  obs[0].key = "rgb";
  c.policy.observations(obs);
  REQUIRE_THROWS_WITH(plan_maze_experiment(c, "exp.yaml"),
                      Catch::Contains("exp.yaml") && Catch::Contains("policy.observations") && Catch::Contains("'rgb'"));
}

TEST_CASE("cec experiment CONFIG runs the maze experiment a config describes, its help lists the table's rows", "[cli]") {
  const auto help = test::cec_cli("experiment --help");
  REQUIRE(help.code == 0);
  for (const auto& m : experiment::method_infos()) CHECK_THAT(help.output, Catch::Contains(m.key));
  const auto none = test::cec_cli("experiment");
  CHECK(none.code != 0);
  CHECK_THAT(none.output, Catch::Contains("CONFIG"));
  // The same plan as `cec quickstart CONFIG` prints (the quickstart is this runner's embedded default).
  const std::string file = "scripts/reproduce/maze/goal_maze_cpu.yaml";
  const auto ex = test::cec_cli("experiment " + file + " --check");
  INFO(ex.output);
  REQUIRE(ex.code == 0);
  CHECK_THAT(ex.output, Catch::Contains(file + ": valid."));
  const auto qs = test::cec_cli("quickstart " + file + " --check");
  REQUIRE(qs.code == 0);
  CHECK(qs.output == ex.output);
}

TEST_CASE("rows a config adds to the table: a run evaluated another way, chosen in methods, checked") {
  MazeExperimentConfig c;
  config::from_yaml(YAML::Load("methods: [mine, lp]\n"
                               "rows:\n"
                               "  - {key: mine, label: Mine, run: cec_td, reset_each_episode: true, sequencing: auto}\n"
                               "  - {key: oracle_again, label: Oracle again, run: ppo_td}\n"),
                    c, "", "exp.yaml");
  const auto p = plan_maze_experiment(c, "exp.yaml");
  CHECK(p.methods == std::vector<std::string>{"mine", "lp"});
  CHECK(job_names(p) == std::vector<std::string>{"cec_td", "cec_lp"});  // the runs its rows read
  CHECK_THAT(experiment::describe_plan(p), Catch::Contains("2 main rows"));
  c.methods = {"oracle_again"};
  CHECK(job_names(plan_maze_experiment(c, "exp.yaml")).empty());  // a PPO source agent: nothing to train
  auto all = with_baselines();
  all.rows = c.rows;
  all.methods = {"all"};
  CHECK(plan_maze_experiment(all, "exp.yaml").methods.size() == 14);  // [all] is the table's rows
  // Bad rows name their key; an unknown method lists the config's rows too.
  auto bad = c;
  bad.rows[1].key = "lp";
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"),
                      Catch::Contains("exp.yaml: rows[1].key: expected a key no other row has") && Catch::Contains("'lp'"));
  bad = c;
  bad.rows[0].run = "cec_tdd";
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"),
                      Catch::Contains("rows[0].run: expected one of: cec_td, cec_lp, dt_md, dt_sd, at_md, at_sd, bc_expert, "
                                      "ppo_lp, ppo_td, cec_td_no_cross_episodic, cec_lp_no_cross_episodic, found 'cec_tdd'"));
  bad = c;
  bad.rows[0].label.clear();
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"), Catch::Contains("rows[0].label"));
  bad = c;
  bad.methods = {"minee"};
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"), Catch::Contains("mine, oracle_again, found 'minee'"));
}

TEST_CASE("jobs a config adds to the table: trained when a row reads them, after the table's of their kind, checked") {
  auto c = with_baselines();
  config::from_yaml(YAML::Load("methods: [td_mine, lp, dt_again, dt_sd]\n"
                               "jobs:\n"
                               "  - {run: cec_mine, method: cec, data: task_difficulty, cross_episodic: false}\n"
                               "  - {run: dt_lp, method: dt, data: learning_progress}\n"
                               "  - {run: cec_unread, method: cec, data: learning_progress}\n"
                               "rows:\n"
                               "  - {key: td_mine, label: Mine (TD), run: cec_mine}\n"
                               "  - {key: dt_again, label: DT (LP), run: dt_lp}\n"),
                    c, "", "exp.yaml");
  const auto p = plan_maze_experiment(c, "exp.yaml");
  // The table's CEC job, the config's CEC job, the table's then the config's baseline job; an
  // unread job is not planned.
  CHECK(job_names(p) == std::vector<std::string>{"cec_lp", "cec_mine", "dt_sd", "dt_lp"});
  // Each trains on the data it names: the config's CEC job on cec_td's curriculum, its DT job on
  // cec_lp's (not dt_sd's single-difficulty one).
  const auto& jobs = p.replicates[0].jobs;
  const auto curriculum_name = [](const experiment::TrainingJob& j) { return j.data.curriculum.name; };
  CHECK(curriculum_name(jobs[1]) == "experiment task difficulty");
  CHECK(curriculum_name(jobs[3]) == curriculum_name(jobs[0]));
  CHECK(curriculum_name(jobs[3]) != curriculum_name(jobs[2]));
  // A job's run is read back by name, written back by the same names.
  CHECK(config::to_yaml(c)["jobs"][1]["data"].as<std::string>() == "learning_progress");
  // Bad jobs name their key.
  auto bad = c;
  bad.jobs[0].run = "cec_td";
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"),
                      Catch::Contains("exp.yaml: jobs[0].run: expected a run folder name") && Catch::Contains("'cec_td'"));
  bad = c;
  bad.jobs[0].run = "cec_td_mine";  // the td_variants' run names
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"), Catch::Contains("jobs[0].run") && Catch::Contains("cec_td_*"));
  bad = c;
  bad.jobs[2].run = "cec_mine";
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"), Catch::Contains("jobs[2].run") && Catch::Contains("'cec_mine'"));
  // Single difficulty is DT's and AT's data.
  bad = c;
  bad.jobs[0].data = experiment::JobData::kSingleDifficulty;
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"),
                      Catch::Contains("jobs[0].data: expected task_difficulty, learning_progress or expert for method cec") &&
                          Catch::Contains("found single_difficulty"));
  bad = c;
  bad.jobs[0].run = "Cec SD";
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"), Catch::Contains("jobs[0].run"));
  bad = c;
  bad.jobs[1].method = "bcq";
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"),
                      Catch::Contains("jobs[1].method: expected one of: cec, dt, at") && Catch::Contains("'bcq'"));
  bad = c;
  bad.jobs[1].data = experiment::JobData::kExpert;
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"), Catch::Contains("jobs[1].data") && Catch::Contains("expert"));
  bad = c;
  bad.jobs[1].cross_episodic = false;
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"), Catch::Contains("jobs[1].cross_episodic"));
  MazeExperimentConfig read;
  REQUIRE_THROWS_WITH(config::from_yaml(YAML::Load("jobs: [{run: x, method: cec, data: everything}]\n"), read, "", "exp.yaml"),
                      Catch::Contains("one of: task_difficulty, learning_progress, single_difficulty, expert"));
  // A row may read a config's job; the refusal of an unknown run lists them too.
  bad = c;
  bad.rows[0].run = "cec_sdd";
  REQUIRE_THROWS_WITH(plan_maze_experiment(bad, "exp.yaml"),
                      Catch::Contains("cec_lp_no_cross_episodic, cec_mine, dt_lp, cec_unread, found 'cec_sdd'"));
}

TEST_CASE("cec experiment evaluates a config's row as the table's row of the same settings (toy size)", "[cli]") {
  const std::string root = std::string(CEC_BINARY_DIR) + "/test_experiment_rows";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  // Two rows that evaluate cec_lp exactly as the table's lp and lp_wiped do.
  std::ofstream(root + "/exp.yaml")
      << "out: " << root << "/exp\nseeds: [0]\nmethods: [lp, lp_wiped, mine, mine_wiped, again]\n"
      << "rows:\n  - {key: mine, label: Mine, run: cec_lp, reset_each_episode: false}\n"
         "  - {key: mine_wiped, label: Mine wiped, run: cec_lp, reset_each_episode: true}\n"
         "  - {key: again, label: Again, run: cec_lp_again}\n"
         "jobs:\n  - {run: cec_lp_again, method: cec, data: learning_progress}\n"
         "lp_frames: 2048\ntd_frames_per_level: 1024\n"
         "ppo: {num_envs: 4, rollout: 64, bptt: 16, minibatches: 2, checkpoint_every: 1000}\n"
         "env: {horizon: 16}\nlp_episodes: 24\nlp_sequence_episodes: 3\ntd_episodes_per_level: 6\n"
         "train: {steps: 3, total_steps: 3, warmup_steps: 1, checkpoint_every: 3, log_every: 1}\n"
         "loader: {chunk_len: 32, max_chunks: 2, batch_size: 2}\n"
         "policy: {txl: {context_len: 32, memory_size: 64}}\n"
         "eval: {runs: 2, batch: 2, sequencing: {test_episodes: 2}}\n";
  const auto r = test::cec_cli("experiment " + root + "/exp.yaml");
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("| Mine |") && Catch::Contains("| Mine wiped |"));
  const std::string seed0 = root + "/exp/seed_0/";
  CHECK(core::read_text(seed0 + "eval_mine/episodes.csv") == core::read_text(seed0 + "eval_lp/episodes.csv"));
  CHECK(core::read_text(seed0 + "eval_mine_wiped/episodes.csv") == core::read_text(seed0 + "eval_lp_wiped/episodes.csv"));
  // A job the config defines as the table's cec_lp is trained to the same weights and evaluates
  // to the same episodes.
  const auto info = test::cec_cli("checkpoint info " + seed0 + "cec_lp " + seed0 + "cec_lp_again");
  REQUIRE(info.code == 0);
  // The two lines without their paths: step, tensor counts and checksum.
  const auto checksum = [](const std::string& line) { return line.substr(line.find("\"step\"")); };
  const size_t nl = info.output.find('\n');
  const std::string second = info.output.substr(nl + 1);
  CHECK(checksum(info.output.substr(0, nl)) == checksum(second.substr(0, second.find('\n'))));
  CHECK(core::read_text(seed0 + "eval_again/episodes.csv") == core::read_text(seed0 + "eval_lp/episodes.csv"));
  std::filesystem::remove_all(root);
}
