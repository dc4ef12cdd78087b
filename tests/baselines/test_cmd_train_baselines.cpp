// The baselines as a user runs them: `cec train` with `method: dt` on a hand-made maze episode
// store and `method: bcq` on a hand-made RoboMimic file (with next_obs, rewards and dones), an
// interrupted run resumed with --resume ends with the parameters and metrics of an uninterrupted
// one, `cec eval` scores the trained run by plain success, bad configs fail naming the key, and
// `cec export` writes a trained run of every method as a checked TorchScript file.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "cec/baselines/baseline_config.h"
#include "cec/config/train_config_file.h"
#include "cec/export/policy_export.h"
#include "cec/core/fs.h"
#include "cec/io/episode_store.h"
#include "cec/io/robomimic.h"
#include "cec/train/checkpoint.h"
#include "cli_run.h"
#include "maze_store_fixture.h"
#include "metric_rows.h"
#include "tfevents_reader.h"

using namespace cec;
namespace fs = std::filesystem;

namespace {

// 6 Lift-like demos of low-dim observations with next_obs, sparse rewards and done_mode-2 dones.
void write_robomimic(const std::string& path) {
  io::RoboMimicWriter w(path, R"({"env_name": "Lift", "env_version": "1.4.1", "type": 1, "env_kwargs": {}})");
  torch::manual_seed(6);
  std::vector<std::string> names;
  for (int d = 0; d < 6; ++d) {
    const int64_t N = 8 + d;
    io::RoboMimicDemo demo;
    const std::map<std::string, int64_t> dims{
        {"robot0_eef_pos", 3}, {"robot0_eef_quat", 4}, {"robot0_gripper_qpos", 2}, {"object", 10}};
    for (const auto& [k, dim] : dims) {
      const torch::Tensor x = torch::randn({N + 1, dim}, torch::kFloat64);
      demo.obs[k] = x.narrow(0, 0, N).clone();
      demo.next_obs[k] = x.narrow(0, 1, N).clone();
    }
    demo.actions = torch::rand({N, 7}, torch::kFloat64) * 2 - 1;
    demo.rewards = torch::zeros({N}, torch::kFloat64);
    demo.rewards[N - 1] = 1.0;
    demo.dones = torch::zeros({N}, torch::kInt64);
    demo.dones[N - 1] = 1;
    names.push_back(w.add_demo(demo));
  }
  w.add_filter_key("train", names);
  w.close();
}

const char* kDtConfig = R"(name: dt_full
method: dt
data:
  curriculum:
    name: hand
    levels:
      - {name: two rooms, sources: [store], task: goal_maze, difficulties: [2], order: stage}
train: {steps: 6, seed: 3, log_every: 1, checkpoint_every: 3}
dt:
  batch_size: 3
  model:
    observations: [{key: symbolic, shape: [4, 9, 9], dtype: uint8}]
    encoder: symbolic
    symbolic: {channels: [4]}
    n_actions: 7
    width: 16
    layers: 1
    heads: 2
    max_ep_len: 16
    n_positions: 64
  optim: {lr: 1.0e-3, warmup_steps: 2, total_steps: 6}
)";

const char* kBcqConfig = R"(name: bcq_full
method: bcq
data:
  curriculum:
    name: hand
    levels:
      - {name: all, sources: [demos.hdf5], filter_keys: [train], order: file}
train: {steps: 4, seed: 4, log_every: 1, checkpoint_every: 2}
bcq:
  critic_layers: [16, 16]
  vae_layers: [16, 16]
  batch: 8
  target_samples: 3
  eval_samples: 5
)";

// Every entry of two archives, recursively: tensors equal exactly, other values equal as printed
// (the optimisers' per-parameter entries, keyed by address, as a multiset).
// Returns the number of tensors compared.
// Every tensor below an archive, as (numel, sum, sum of squares), sorted.
void tensor_digests(torch::serialize::InputArchive& ar, std::vector<std::tuple<int64_t, double, double>>& out) {
  for (const auto& key : ar.keys()) {
    torch::Tensor t;
    torch::serialize::InputArchive sub;
    if (ar.try_read(key, t)) {
      const auto d = t.to(torch::kDouble);
      out.emplace_back(t.numel(), d.sum().item<double>(), d.square().sum().item<double>());
    } else if (ar.try_read(key, sub)) {
      tensor_digests(sub, out);
    }
  }
}

int compare_archives(torch::serialize::InputArchive& a, torch::serialize::InputArchive& b, const std::string& path) {
  auto ka = a.keys(), kb = b.keys();
  std::sort(ka.begin(), ka.end());
  std::sort(kb.begin(), kb.end());
  INFO(path);
  REQUIRE(ka.size() == kb.size());
  // Optimiser state is keyed by parameter address, which differs by process: compare its tensors
  // as a sorted multiset instead.
  if (!ka.empty() && ka[0].rfind("0x", 0) == 0) {
    std::vector<std::tuple<int64_t, double, double>> da, db;
    tensor_digests(a, da);
    tensor_digests(b, db);
    std::sort(da.begin(), da.end());
    std::sort(db.begin(), db.end());
    const bool same = da == db;
    CHECK(same);
    return static_cast<int>(da.size());
  }
  REQUIRE(ka == kb);
  int tensors = 0;
  for (const auto& key : ka) {
    INFO(path + "/" + key);
    torch::Tensor ta, tb;
    if (a.try_read(key, ta)) {
      REQUIRE(b.try_read(key, tb));
      CHECK(torch::equal(ta, tb));
      ++tensors;
      continue;
    }
    torch::serialize::InputArchive sa, sb;
    if (a.try_read(key, sa)) {
      REQUIRE(b.try_read(key, sb));
      tensors += compare_archives(sa, sb, path + "/" + key);
      continue;
    }
    c10::IValue va, vb;
    REQUIRE(a.try_read(key, va));
    REQUIRE(b.try_read(key, vb));
    // The optimisers' param_groups name their parameters by address: those differ by process.
    if (path.find("param_groups") != std::string::npos) continue;
    std::ostringstream sa_text, sb_text;
    sa_text << va;
    sb_text << vb;
    CHECK(sa_text.str() == sb_text.str());
  }
  return tensors;
}

int same_contents(const baselines::Algorithm& x, const baselines::Algorithm& y) {
  auto reload = [](const baselines::Algorithm& alg) {
    torch::serialize::OutputArchive out;
    alg.save(out);
    std::ostringstream bytes;
    out.save_to(bytes);
    std::istringstream in(bytes.str());
    torch::serialize::InputArchive ar;
    ar.load_from(in);
    return ar;
  };
  auto a = reload(x), b = reload(y);
  return compare_archives(a, b, "checkpoint");
}

// Trains `config` whole (name a) and in two parts (name b: steps/2, then --resume), and checks
// that both runs end with identical checkpoints contents and metrics.
// What TensorBoard shows of a baseline run equals its metrics.csv: for every column but step, the
// scalar train/<column> at each row's step (empty fields: no point), across a resume's files.
void check_tensorboard_equals_metrics(const std::string& run_dir) {
  std::istringstream in(core::read_text(run_dir + "/metrics.csv"));
  const auto split = [](const std::string& line) {
    std::vector<std::string> out(1);
    for (const char c : line) {
      if (c == ',')
        out.emplace_back();
      else
        out.back().push_back(c);
    }
    return out;
  };
  std::string line;
  std::getline(in, line);
  const auto columns = split(line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) rows.push_back(split(line));
  const auto files = test::tfevents_files(run_dir);
  REQUIRE(!files.empty());
  for (size_t c = 1; c < columns.size(); ++c) {
    INFO(run_dir << ": train/" << columns[c]);
    const auto view = test::tfevents_view(files, "train/" + columns[c]);
    std::vector<std::pair<int64_t, double>> want;
    for (const auto& row : rows)
      if (!row.at(c).empty()) want.emplace_back(std::stoll(row[0]), std::stod(row[c]));
    REQUIRE(view.size() == want.size());
    for (size_t i = 0; i < want.size(); ++i) {
      CHECK(view[i].first == want[i].first);
      CHECK(view[i].second == Approx(want[i].second).epsilon(1e-6));
    }
  }
}

void check_resume(const std::string& root, const std::string& file, int64_t steps) {
  auto a = test::cec_cli("train " + file + " runs_dir=" + root + " name=a");
  INFO(a.output);
  REQUIRE(a.code == 0);
  auto b1 = test::cec_cli("train " + file + " runs_dir=" + root + " name=b train.steps=" + std::to_string(steps / 2));
  INFO(b1.output);
  REQUIRE(b1.code == 0);
  // A second start without --resume refuses to overwrite.
  auto again = test::cec_cli("train " + file + " runs_dir=" + root + " name=b");
  CHECK(again.code != 0);
  CHECK_THAT(again.output, Catch::Contains("--resume"));
  auto b2 = test::cec_cli("train " + file + " runs_dir=" + root + " name=b --resume");
  INFO(b2.output);
  REQUIRE(b2.code == 0);
  CHECK_THAT(b2.output, Catch::Contains("steps " + std::to_string(steps / 2) + " -> " + std::to_string(steps)));
  // The same parameters, optimiser moments and kept statistics, exactly.
  const auto config = config::load_baseline_config(root + "/a/config.yaml", {});
  auto alg_a = baselines::make_algorithm(config), alg_b = baselines::make_algorithm(config);
  baselines::load_baseline_checkpoint(*train::latest_checkpoint(root + "/a/checkpoints"), *alg_a);
  const auto meta_b = baselines::load_baseline_checkpoint(*train::latest_checkpoint(root + "/b/checkpoints"), *alg_b);
  CHECK(meta_b.step == steps);
  CHECK(same_contents(*alg_a, *alg_b) > 0);
  const auto rows_a = test::metric_rows(root + "/a"), rows_b = test::metric_rows(root + "/b");
  CHECK(rows_a.size() == static_cast<size_t>(steps + 1));
  CHECK(rows_a == rows_b);
  check_tensorboard_equals_metrics(root + "/a");
  check_tensorboard_equals_metrics(root + "/b");
  // train.tensorboard: false writes metrics.csv only.
  auto off = test::cec_cli("train " + file + " runs_dir=" + root + " name=off train.steps=1 train.tensorboard=false");
  INFO(off.output);
  REQUIRE(off.code == 0);
  CHECK(fs::exists(root + "/off/metrics.csv"));
  CHECK(test::tfevents_files(root + "/off").empty());
}

}  // namespace

TEST_CASE("cec train method dt: trains, resumes exactly, and cec eval scores it by plain success", "[cli]") {
  const std::string root = std::string(CEC_BINARY_DIR) + "/test_cmd_train_dt";
  fs::remove_all(root);
  fs::create_directories(root);
  test::write_maze_store(root + "/store");
  // The curriculum's sources are relative to its data_dir.
  std::ofstream(root + "/dt.yaml") << kDtConfig;
  const std::string file = root + "/dt.yaml data.curriculum.data_dir=" + root;
  check_resume(root, file, 6);

  std::ofstream(root + "/eval.yaml") << "name: ev\nruns_dir: " << root
                                     << "\npolicy: trained\nlabel: DT\n"
                                        "env: {task: goal_maze, observation: symbolic, symbolic_size: 9, "
                                        "difficulty: 2, horizon: 12}\n"
                                        "eval: {runs: 2, batch: 2, threads: 1, seed: 3, "
                                        "sequencing: {mode: none, test_episodes: 2}}\n";
  const auto ev = test::cec_cli("eval " + root + "/eval.yaml --checkpoint " + root + "/a");
  INFO(ev.output);
  REQUIRE(ev.code == 0);
  CHECK_THAT(ev.output, Catch::Contains("| DT | "));
  CHECK_THAT(ev.output, Catch::Contains(" | plain | "));
  CHECK_THAT(core::read_text(root + "/ev/summary.json"), Catch::Contains("\"paper_rule\": \"plain\""));
  // DT's memory rule is the method's: reset_each_episode is refused, naming the run and the key.
  for (const std::string value : {"true", "false"}) {
    const auto reset = test::cec_cli("eval " + root + "/eval.yaml --checkpoint " + root + "/a name=ev_" + value +
                                     " reset_each_episode=" + value);
    CHECK(reset.code != 0);
    CHECK_THAT(reset.output, Catch::Contains(root + "/a/checkpoints/step_00000006.pt: reset_each_episode: expected left out "
                                                "for a baseline run") &&
                                 Catch::Contains("found " + value));
  }

  // Bad configs: an unknown method, actions outside the model's range, a CEC checkpoint loader
  // pointed at a baseline run.
  const auto bad_method = test::cec_cli("train " + file + " runs_dir=" + root + " name=c method=dtt");
  CHECK(bad_method.code != 0);
  CHECK_THAT(bad_method.output, Catch::Contains("method: expected one of: cec, dt, at, bc_rnn, bcq, cql"));
  const auto bad_actions = test::cec_cli("train " + file + " runs_dir=" + root + " name=d dt.model.n_actions=3");
  CHECK(bad_actions.code != 0);
  CHECK_THAT(bad_actions.output, Catch::Contains("actions: expected indices in [0, 3)"));
  const auto bcq_on_store = test::cec_cli("train " + file + " runs_dir=" + root + " name=e method=bcq");
  CHECK(bcq_on_store.code != 0);
  CHECK_THAT(bcq_on_store.output, Catch::Contains("next_obs"));
  fs::remove_all(root);
}

TEST_CASE("cec train method bcq on a RoboMimic file: resumes exactly and evaluates on Lift", "[cli]") {
  const std::string root = std::string(CEC_BINARY_DIR) + "/test_cmd_train_bcq";
  fs::remove_all(root);
  fs::create_directories(root);
  write_robomimic(root + "/demos.hdf5");
  std::ofstream(root + "/bcq.yaml") << kBcqConfig;
  const std::string file = root + "/bcq.yaml data.curriculum.data_dir=" + root;
  check_resume(root, file, 4);
  std::ofstream(root + "/eval.yaml") << "name: ev\nruns_dir: " << root
                                     << "\npolicy: trained\nlabel: BCQ\nsuite: manip\n"
                                        "manip: {task: lift, horizon: 10}\n"
                                        "eval: {runs: 1, batch: 1, threads: 1, seed: 3, "
                                        "sequencing: {mode: none, test_episodes: 1}}\n";
  const auto ev = test::cec_cli("eval " + root + "/eval.yaml --checkpoint " + root + "/a --all-checkpoints");
  INFO(ev.output);
  REQUIRE(ev.code == 0);
  CHECK_THAT(ev.output, Catch::Contains("BCQ (max over 2 checkpoints"));
  CHECK_THAT(ev.output, Catch::Contains(" | plain | "));
  fs::remove_all(root);
}

TEST_CASE("cec export on trained baseline runs (every method) writes a checked TorchScript file", "[cli][export]") {
  const std::string root = std::string(CEC_BINARY_DIR) + "/test_cmd_export_baselines";
  fs::remove_all(root);
  fs::create_directories(root);
  test::write_maze_store(root + "/store");
  write_robomimic(root + "/demos.hdf5");
  std::ofstream(root + "/dt.yaml") << kDtConfig;
  std::ofstream(root + "/bcq.yaml") << kBcqConfig;
  // AT, BC-RNN and CQL as DT and BCQ, each with its own small section.
  std::string at = kDtConfig;
  at.replace(at.find("method: dt"), 10, "method: at");
  at.replace(at.find("\ndt:"), 4, "\nat:");
  at.replace(at.find("batch_size: 3"), 13, "batch_size: 2");
  at.replace(at.find("n_positions: 64"), 15, "n_positions: 400");
  at.replace(at.find("max_ep_len: 16"), 14, "max_ep_len: 64");  // chain timesteps
  std::ofstream(root + "/at.yaml") << at;
  const std::string robo_head = std::string(kBcqConfig).substr(0, std::string(kBcqConfig).find("bcq:\n"));
  auto with_method = [&](const std::string& method, const std::string& section) {
    std::string c = robo_head;
    c.replace(c.find("method: bcq"), 11, "method: " + method);
    return c + section;
  };
  std::ofstream(root + "/bc_rnn.yaml") << with_method("bc_rnn", "bc_rnn: {rnn_hidden: 16, batch: 4}\n");
  std::ofstream(root + "/cql.yaml") << with_method("cql", "cql: {actor_layers: [16], critic_layers: [16], batch: 8, cql_samples: 2}\n");
  for (const std::string method : {"dt", "at", "bc_rnn", "bcq", "cql"}) {
    INFO(method);
    const auto tr = test::cec_cli("train " + root + "/" + method + ".yaml data.curriculum.data_dir=" + root +
                                  " runs_dir=" + root + " name=" + method);
    INFO(tr.output);
    REQUIRE(tr.code == 0);
    const std::string out = root + "/" + method + ".pt";
    const auto ex = test::cec_cli("export " + root + "/" + method + " --out " + out);
    INFO(ex.output);
    REQUIRE(ex.code == 0);
    CHECK_THAT(ex.output, Catch::Contains("\"method\": \"" + method + "\"") && Catch::Contains("check_max_abs_diff") &&
                              Catch::Contains(method == "dt" || method == "at" ? "step_00000006.pt" : "step_00000004.pt"));
    CHECK(fs::exists(out));
    CHECK_FALSE(fs::exists(out + ".tmp"));
    std::string meta;
    auto m = exporting::load_exported(out, &meta);
    CHECK(m.attr("method").toStringRef() == method);
    const bool maze = method == "dt" || method == "at";
    CHECK_THAT(meta, Catch::Contains(maze ? "\"preset\": \"maze\"" : "\"preset\": \"manip\""));
  }
  // A path that is no run: the one run loader's error, whatever the method.
  const auto missing = test::cec_cli("export " + root + "/missing --out " + root + "/x.pt");
  CHECK(missing.code != 0);
  CHECK_THAT(missing.output, Catch::Contains("missing: expected a training run folder or checkpoint file"));
  fs::remove_all(root);
}
