// A method registered from outside the library (tests/toy_method/: one folder, one
// CEC_REGISTER_METHOD line) is trained, resumed, evaluated and exported through the CLI of the
// binary it is linked into (cec-toy), by the same loop, loader and export as the paper's baselines;
// the plain `cec` binary, without the registration, refuses it listing the methods it has.
#include <torch/torch.h>
// After LibTorch: its glog headers define a CHECK macro that Catch's must replace.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cec/baselines/baseline_export.h"
#include "cec/baselines/method_registry.h"
#include "cec/core/fs.h"
#include "cec/dist/group.h"
#include "cec/export/policy_export.h"
#include "cli_run.h"
#include "maze_store_fixture.h"
#include "metric_rows.h"

using namespace cec;
namespace fs = std::filesystem;

namespace {

const char* kToyConfig = R"(name: toy
method: toy_linear
data:
  curriculum:
    name: hand
    levels:
      - {name: two rooms, sources: [store], task: goal_maze, difficulties: [2], order: stage}
train: {steps: 8, seed: 5, log_every: 1, checkpoint_every: 4}
toy_linear: {n_actions: 7, batch: 8, lr: 0.01}
)";

// The CLI with the toy method registered (built with the suite, tests/CMakeLists.txt).
test::Run cec_toy(const std::string& args) { return test::run_binary(std::string(CEC_BINARY_DIR) + "/tests/cec-toy", args); }

}  // namespace

TEST_CASE("a method registered outside the library trains, resumes, evaluates and exports through the CLI", "[cli]") {
  const std::string root = std::string(CEC_BINARY_DIR) + "/test_toy_method";
  fs::remove_all(root);
  fs::create_directories(root);
  test::write_maze_store(root + "/store");
  std::ofstream(root + "/toy.yaml") << kToyConfig;
  const std::string file = root + "/toy.yaml data.curriculum.data_dir=" + root + " runs_dir=" + root;

  // Without the registration the method does not exist: the plain binary lists what it has.
  const auto plain = test::cec_cli("train " + file);
  CHECK(plain.code != 0);
  CHECK_THAT(plain.output, Catch::Contains("method: expected one of: cec, dt, at, bc_rnn, bcq, cql, found 'toy_linear'"));
  const auto bad = cec_toy("train " + file + " method=toy");
  CHECK(bad.code != 0);
  CHECK_THAT(bad.output, Catch::Contains("method: expected one of: cec, dt, at, bc_rnn, bcq, cql, toy_linear, found 'toy'"));
  // Its own section's keys are read and checked by the config reader as any method's.
  const auto bad_key = cec_toy("train " + file + " toy_linear.lr=-1");
  CHECK(bad_key.code != 0);
  CHECK_THAT(bad_key.output, Catch::Contains("toy_linear.lr: expected a positive learning rate, found -1"));

  // Trained by the baselines' loop: metrics, checkpoints, the resolved config with its section.
  const auto full = cec_toy("train " + file + " name=full");
  INFO(full.output);
  REQUIRE(full.code == 0);
  CHECK_THAT(full.output, Catch::Contains("(toy_linear): steps 0 -> 8"));
  CHECK(fs::exists(root + "/full/checkpoints/step_00000008.pt"));
  CHECK_THAT(core::read_text(root + "/full/config.yaml"), Catch::Contains("toy_linear:") && Catch::Contains("lr: 0.01"));
  // Interrupted at step 4 and resumed: the same metrics rows as the uninterrupted run.
  const auto half = cec_toy("train " + file + " name=half train.steps=4");
  REQUIRE(half.code == 0);
  const auto resumed = cec_toy("train " + file + " name=half --resume");
  INFO(resumed.output);
  REQUIRE(resumed.code == 0);
  CHECK_THAT(resumed.output, Catch::Contains("steps 4 -> 8"));
  CHECK(test::metric_rows(root + "/half") == test::metric_rows(root + "/full"));

  // Evaluated by `cec eval` as a baseline: plain success, its own label.
  std::ofstream(root + "/eval.yaml") << "name: ev\nruns_dir: " << root
                                     << "\npolicy: trained\nlabel: Toy\n"
                                        "env: {task: goal_maze, observation: symbolic, symbolic_size: 9, "
                                        "difficulty: 2, horizon: 12}\n"
                                        "eval: {runs: 2, batch: 2, threads: 1, seed: 3, "
                                        "sequencing: {mode: none, test_episodes: 2}}\n";
  const auto ev = cec_toy("eval " + root + "/eval.yaml --checkpoint " + root + "/full");
  INFO(ev.output);
  REQUIRE(ev.code == 0);
  CHECK_THAT(ev.output, Catch::Contains("| Toy | ") && Catch::Contains(" | plain | "));

  // Exported: the method's own TorchScript step, checked by `cec export` against the native
  // policy, and here against argmax(W x + b) from the checkpoint's own tensors.
  const std::string out = root + "/toy.pt";
  const auto ex = cec_toy("export " + root + "/full --out " + out);
  INFO(ex.output);
  REQUIRE(ex.code == 0);
  CHECK_THAT(ex.output, Catch::Contains("\"method\": \"toy_linear\"") && Catch::Contains("\"preset\": \"maze\""));
  torch::serialize::InputArchive ar;
  ar.load_from(root + "/full/checkpoints/step_00000008.pt");
  torch::serialize::InputArchive algorithm;
  ar.read("algorithm", algorithm);
  torch::Tensor weight, bias;
  algorithm.read("weight", weight);
  algorithm.read("bias", bias);
  REQUIRE(weight.sizes() == torch::IntArrayRef({7, 4 * 9 * 9}));
  baselines::ExportedBaselineRunner runner(exporting::load_exported(out));
  torch::manual_seed(11);
  const auto obs = torch::randint(0, 2, {5, 4, 9, 9}, torch::kUInt8);
  const auto start = torch::ones({5}, torch::kBool);
  const auto actions = runner.step({{"symbolic", obs}}, torch::zeros({5}), start, start);
  const auto by_hand = (obs.to(torch::kFloat32).reshape({5, -1}).matmul(weight.t()) + bias).argmax(-1);
  CHECK(actions.equal(by_hand));

  // `cec checkpoint info` reads the method's checkpoint without its config: the method, the step,
  // its tensors (bias and weight, in name order) and their checksum, computed here from the
  // tensors read above; the resumed run's last checkpoint is the uninterrupted one's.
  const auto info = cec_toy("checkpoint info " + root + "/full " + root + "/half/checkpoints/step_00000004.pt");
  INFO(info.output);
  REQUIRE(info.code == 0);
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(dist::checksum({bias, weight})));
  CHECK_THAT(info.output, Catch::Contains("\"method\": \"toy_linear\", \"step\": 8, \"parameter_tensors\": 2, "
                                          "\"parameter_values\": 2275, \"checksum\": \"" + std::string(hex) + "\""));
  CHECK_THAT(info.output, Catch::Contains("\"step\": 4, "));
  const auto resumed_info = cec_toy("checkpoint info " + root + "/half");
  REQUIRE(resumed_info.code == 0);
  CHECK_THAT(resumed_info.output, Catch::Contains("\"checksum\": \"" + std::string(hex) + "\""));
  fs::remove_all(root);
}

TEST_CASE("the method registry refuses a second method of a name, CEC's name and an incomplete entry", "[baselines]") {
  const auto& dt = *baselines::find_method("dt");
  const size_t before = baselines::registered_methods().size();
  CHECK_THROWS_WITH(baselines::register_method(dt), Catch::Contains("registering 'dt': a method of that name is registered"));
  baselines::MethodEntry cec_named = dt;
  cec_named.name = "cec";
  CHECK_THROWS_WITH(baselines::register_method(cec_named), Catch::Contains("the name is CEC's own method"));
  baselines::MethodEntry incomplete = dt;
  incomplete.name = "dt2";
  incomplete.script = nullptr;
  CHECK_THROWS_WITH(baselines::register_method(incomplete), Catch::Contains("every function of the entry is needed"));
  CHECK(baselines::registered_methods().size() == before);
  // The paper's five, in the order of its tables.
  std::string names;
  for (const auto& m : baselines::registered_methods()) names += m.name + " ";
  CHECK(names == "dt at bc_rnn bcq cql ");
}
