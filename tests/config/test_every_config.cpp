// Every YAML file the project ships (scripts/configs/**, scripts/reproduce/maze/*) parses and
// validates as the command that reads it does, from a working directory outside the checkout: the
// input paths a config names are relative to the config file, and they resolve to the checkout's
// folders. Overrides on the command line stay relative to the working directory.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "cec/baselines/rc/at.h"
#include "cec/config/train_config_file.h"
#include "cec/core/yaml_bind.h"
#include "cec/eval/eval_run.h"
#include "cec/rl/ppo_options.h"
#include "cli_run.h"
#include "test_paths.h"

using namespace cec;
namespace fs = std::filesystem;

namespace {

// Runs the body from a fresh folder outside the checkout, so that nothing resolves by accident.
struct Elsewhere {
  fs::path old = fs::current_path();
  fs::path dir = fs::temp_directory_path() / ("cec_configs_" + std::to_string(::getpid()));
  Elsewhere() {
    fs::create_directories(dir);
    fs::current_path(dir);
  }
  ~Elsewhere() {
    fs::current_path(old);
    fs::remove_all(dir);
  }
};

std::vector<fs::path> yaml_files(const fs::path& root) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

const fs::path kSource = fs::path(CEC_SOURCE_DIR);

// The checkout folders a shipped config may point its data at.
bool inside_checkout(const std::string& path) {
  const fs::path p = fs::path(path).lexically_normal();
  for (const char* allowed : {"data", "runs"}) {
    const fs::path base = (kSource / allowed).lexically_normal();
    const auto rel = p.lexically_relative(base);
    if (!rel.empty() && *rel.begin() != "..") return true;
  }
  return false;
}

}  // namespace

TEST_CASE("every shipped config parses and validates from outside the checkout", "[configs]") {
  Elsewhere away;
  int counted = 0;
  for (const auto& path : yaml_files(kSource / "scripts/configs")) {
    const std::string file = path.string();
    const std::string name = path.filename().string();
    INFO(file);
    ++counted;
    if (path.parent_path().filename() == "curricula") {
      data::DataOptions data;
      config::from_yaml(config::load_with_overrides(file, {}, {"curriculum.data_dir"}), data, "", file);
      REQUIRE_NOTHROW(curricula::validate(data.curriculum, file));
      CHECK(fs::path(data.curriculum.data_dir).is_absolute());
      CHECK(inside_checkout(data.curriculum.data_dir));
    } else if (name.rfind("train_", 0) == 0) {
      const auto any = config::load_any_train_config(file, {});
      if (any.cec) {
        const auto& tc = *any.cec;
        if (!tc.data_file.empty()) {
          CHECK(fs::exists(tc.data_file));
          CHECK(inside_checkout(tc.data.curriculum.data_dir));
        }
        // A maze policy acts in its task's action set (Watermaze 15, the others 7).
        const auto& levels = tc.data.curriculum.levels;
        if (tc.policy.head() == cec::models::HeadKind::kCategorical && !levels.empty() && !levels[0].task.empty()) {
          envs::maze::MazeEnvOptions env;
          env.task = levels[0].task;
          if (!levels[0].difficulties.empty()) env.difficulty = levels[0].difficulties[0];
          CHECK(envs::maze::make_env(env, file)->spec().action.num_actions == tc.policy.categorical().n_actions());
        }
      } else {
        REQUIRE(any.baseline);
        const auto& bc = *any.baseline;
        CHECK(fs::exists(bc.data_file));
        CHECK(inside_checkout(bc.data.curriculum.data_dir));
      }
    } else if (name.rfind("ppo_", 0) == 0) {
      const auto options = config::load_options<rl::PpoOptions>(file, {});
      REQUIRE_NOTHROW(rl::validate(options, file));
    } else if (name.rfind("eval_", 0) == 0) {
      const auto options = config::load_options<eval::EvalConfig>(file, {});
      REQUIRE_NOTHROW(eval::validate(options, file));
    } else {
      FAIL("a config of no known kind (curricula/, train_, ppo_, eval_): " << file);
    }
  }
  CHECK(counted > 50);
}

TEST_CASE("the reproduction scripts' experiment configs pass the runner's --check", "[configs][cli]") {
  int counted = 0;
  for (const auto& path : yaml_files(kSource / "scripts/reproduce/maze")) {
    INFO(path.string());
    ++counted;
    // From the checkout's parent folder: the dt/at configs they name are relative to the file.
    const auto r = test::cec_cli("quickstart " + path.string() + " --check");
    CHECK(r.code == 0);
    if (path.filename() == "positive_control.yaml") {
      // The positive control: the demonstrator's worlds, the learning-progress rows only.
      CHECK_THAT(r.output, Catch::Contains("valid.") && Catch::Contains("explorer_lp") &&
                               Catch::Contains("cec_lp cec_lp_no_cross_episodic"));
      continue;
    }
    CHECK_THAT(r.output, Catch::Contains("valid.") && Catch::Contains("dt_md") && Catch::Contains("at_sd"));
  }
  CHECK(counted == 7);  // three tasks x cpu, paper; the positive control
  // DT's and AT's sequence capacity follows the task's horizon (Watermaze 100 steps: DT 3 x 100
  // tokens; Irreversible Path 200: AT 5 x 200 x 3 episodes, its own config's chains of 1-3), not the
  // Goal Maze config; before, Watermaze's DT stopped after an hour of source agents and CEC training.
  const auto water = test::cec_cli("quickstart scripts/reproduce/maze/watermaze_cpu.yaml --check");
  CHECK_THAT(water.output, Catch::Contains("dt_md: n_positions 256 -> 300, max_ep_len 64 -> 100"));
  const auto ip = test::cec_cli(
      "quickstart scripts/reproduce/maze/irreversible_path_cpu.yaml --check methods=[at_md] "
      "at_config=scripts/configs/train_at_goal_maze_md.yaml");
  CHECK_THAT(ip.output, Catch::Contains("at_md: n_positions 1280 -> 4000, max_ep_len 256 -> 800"));
  // Irreversible Path's own AT config has the release's settings for the task (chains of 1-3,
  // batch 1, 2 test episodes as context) and the capacity its horizon needs, raised by nothing.
  const auto ip_at = config::load_baseline_config(
      (kSource / "scripts/configs/train_at_irreversible_path_md.yaml").string(), {});
  const auto release = baselines::rc::AtOptions::irreversible_path();
  CHECK(ip_at.options<baselines::rc::AtOptions>().batch_size == release.batch_size);
  CHECK(ip_at.options<baselines::rc::AtOptions>().chain.episodes_min == release.chain.episodes_min);
  CHECK(ip_at.options<baselines::rc::AtOptions>().chain.episodes_max == release.chain.episodes_max);
  CHECK(ip_at.options<baselines::rc::AtOptions>().eval_context_episodes == release.eval_context_episodes);
  const auto ip_own = test::cec_cli("quickstart scripts/reproduce/maze/irreversible_path_cpu.yaml --check methods=[at_md]");
  CHECK(ip_own.code == 0);
  CHECK_THAT(ip_own.output, !Catch::Contains("at_md: n_positions"));
  // The embedded defaults are the main job's nine rows.
  const auto r = test::cec_cli("quickstart --check");
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("9 main rows"));
  // A method the runner does not know fails naming the key and the allowed ones.
  const auto bad = test::cec_cli("quickstart --check methods=[td_fixed,ours]");
  CHECK(bad.code != 0);
  CHECK_THAT(bad.output, Catch::Contains("methods") && Catch::Contains("'ours'") && Catch::Contains("td_auto"));
  const auto no_dt = test::cec_cli("quickstart --check methods=[dt_md]");
  CHECK(no_dt.code != 0);
  CHECK_THAT(no_dt.output, Catch::Contains("dt_config"));
}

TEST_CASE("paths in a config file are relative to it, overrides are relative to the working directory", "[configs]") {
  Elsewhere away;
  const fs::path cfg_dir = away.dir / "exp" / "configs";
  fs::create_directories(cfg_dir / "curricula");
  {
    std::ofstream(cfg_dir / "curricula" / "c.yaml") << "curriculum:\n  data_dir: ../../data\n  sources: [s]\n"
                                                        "  levels: [{name: a}]\n";
    std::ofstream(cfg_dir / "t.yaml") << "name: t\npreset: maze\ndata_file: curricula/c.yaml\n";
    std::ofstream(cfg_dir / "u.yaml") << "name: u\npreset: maze\ndata_file: curricula/c.yaml\n"
                                         "data: {curriculum: {data_dir: here}}\n";
  }
  const std::string t = (cfg_dir / "t.yaml").string();
  // Loaded from a relative path in another folder: data_file and the preset's data_dir follow the files.
  fs::current_path(away.dir / "exp");
  const auto a = config::load_train_config("configs/t.yaml", {});
  CHECK(a.data_file == (cfg_dir / "curricula" / "c.yaml").string());
  CHECK(a.data.curriculum.data_dir == (away.dir / "exp" / "data").string());
  // The train config's own data_dir is relative to the train config.
  const auto b = config::load_train_config("configs/u.yaml", {});
  CHECK(b.data.curriculum.data_dir == (cfg_dir / "here").string());
  // A command-line override is taken as given (relative to the working directory).
  const auto c = config::load_train_config(t, {"data.curriculum.data_dir=mine"});
  CHECK(c.data.curriculum.data_dir == "mine");
  // Absolute paths are left alone.
  const auto d = config::load_train_config(t, {"data_file=" + (cfg_dir / "curricula" / "c.yaml").string()});
  CHECK(d.data.curriculum.data_dir == (away.dir / "exp" / "data").string());
  CHECK(config::resolve_against("/x/y/f.yaml", "/abs") == "/abs");
  CHECK(config::resolve_against("/x/y/f.yaml", "../z/./w") == "/x/z/w");

  // The config.yaml a run folder keeps names its data absolutely (the override's "mine" against
  // the working directory), so loading it again, from anywhere, reads the same data; the relative
  // path as given would have been read against the run folder.
  const fs::path run = away.dir / "exp" / "runs" / "t";
  fs::create_directories(run);
  std::ofstream(run / "config.yaml") << config::run_config_yaml(c);
  fs::current_path(away.dir);
  const auto again = config::load_train_config((run / "config.yaml").string(), {});
  CHECK(again.data.curriculum.data_dir == (away.dir / "exp" / "mine").string());
  CHECK(again.data_file == c.data_file);
  std::ofstream(cfg_dir / "b.yaml") << "name: b\nmethod: bc_rnn\n";
  fs::current_path(away.dir / "exp");
  const auto bc = config::load_baseline_config((cfg_dir / "b.yaml").string(), {"data.curriculum.data_dir=mine"});
  CHECK(bc.data.curriculum.data_dir == "mine");
  std::ofstream(run / "baseline.yaml") << config::run_config_yaml(bc);
  fs::current_path(away.dir);
  CHECK(config::load_baseline_config((run / "baseline.yaml").string(), {}).data.curriculum.data_dir ==
        (away.dir / "exp" / "mine").string());
}
