// Checkpoints: an exact round trip of model, AdamW state and metadata; clear errors for files that
// are not checkpoints or that belong to another model.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/train/checkpoint.h"
#include "cec/train/torch_rng.h"
#include "scratch.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using namespace cec::train;

namespace {
struct NetImpl : torch::nn::Module {
  explicit NetImpl(int64_t hidden) {
    a = register_module("a", torch::nn::Linear(3, hidden));
    norm = register_module("norm", torch::nn::BatchNorm1d(hidden));
    b = register_module("b", torch::nn::Linear(hidden, 2));
  }
  torch::Tensor forward(const torch::Tensor& x) { return b(torch::relu(norm(a(x)))); }
  torch::nn::Linear a{nullptr}, b{nullptr};
  torch::nn::BatchNorm1d norm{nullptr};
};
TORCH_MODULE(Net);

void adam_step(Net& net, torch::optim::AdamW& opt, const torch::Tensor& x) {
  opt.zero_grad();
  net->forward(x).pow(2).sum().backward();
  opt.step();
}

}  // namespace

TEST_CASE("a checkpoint restores parameters, buffers, AdamW moments and metadata exactly") {
  const std::string dir = cec::test::fresh_dir("test_tmp/train", "checkpoint_roundtrip");
  torch::manual_seed(1);
  Net net(5);
  torch::optim::AdamW opt(net->parameters(), torch::optim::AdamWOptions(1e-2).weight_decay(0.1));
  const auto x = torch::randn({4, 3});
  adam_step(net, opt, x);
  adam_step(net, opt, x);

  CheckpointMeta meta;
  meta.step = 2;
  meta.schedule_step = 2;
  meta.source_state = "line one\nline two";
  meta.rng_state = "12 34";
  meta.torch_rng_state = cec::train::torch_rng_state();
  meta.elapsed_s = 1.5;
  const std::string path = checkpoint_path(dir, 2);
  save_checkpoint(path, *net, opt, meta);
  REQUIRE_FALSE(cec::core::file_exists(path + ".tmp"));

  torch::manual_seed(99);
  Net other(5);
  torch::optim::AdamW other_opt(other->parameters(), torch::optim::AdamWOptions(1e-2).weight_decay(0.1));
  const CheckpointMeta back = load_checkpoint(path, *other, &other_opt);
  REQUIRE(back.step == 2);
  REQUIRE(back.schedule_step == 2);
  REQUIRE(back.source_state == meta.source_state);
  REQUIRE(back.rng_state == meta.rng_state);
  REQUIRE(torch::equal(back.torch_rng_state, meta.torch_rng_state));
  REQUIRE(back.elapsed_s == 1.5);
  for (const auto& p : net->named_parameters()) REQUIRE(torch::equal(p.value(), other->named_parameters()[p.key()]));
  for (const auto& p : net->named_buffers()) REQUIRE(torch::equal(p.value(), other->named_buffers()[p.key()]));
  // The optimiser continues identically: the moments and step counts came back.
  adam_step(net, opt, x);
  adam_step(other, other_opt, x);
  for (const auto& p : net->named_parameters()) REQUIRE(torch::equal(p.value(), other->named_parameters()[p.key()]));
}

TEST_CASE("checkpoints are listed by step and temporaries are ignored") {
  const std::string dir = cec::test::fresh_dir("test_tmp/train", "checkpoint_list");
  Net net(2);
  torch::optim::AdamW opt(net->parameters());
  for (int64_t s : {20, 5, 100}) save_checkpoint(checkpoint_path(dir, s), *net, opt, CheckpointMeta{s, s});
  std::ofstream(checkpoint_path(dir, 200) + ".tmp") << "half written";
  std::ofstream(dir + "/notes.txt") << "x";
  const auto all = list_checkpoints(dir);
  REQUIRE(all.size() == 3);
  REQUIRE(all[0].first == 5);
  REQUIRE(all[2].first == 100);
  REQUIRE(*latest_checkpoint(dir) == checkpoint_path(dir, 100));
  REQUIRE_FALSE(latest_checkpoint(dir + "/missing").has_value());
}

TEST_CASE("the run-folder rules of every trainer: keep the newest N checkpoints, a new run needs an empty folder") {
  const std::string run = cec::test::fresh_dir("test_tmp/train", "checkpoint_rules");
  const std::string dir = run + "/checkpoints";
  fs::create_directories(dir);
  // No checkpoints yet: a new run may start; resuming is allowed either way.
  require_new_run(run, "r", false, "test");
  Net net(2);
  torch::optim::AdamW opt(net->parameters());
  for (int64_t s : {10, 20, 30, 40}) save_checkpoint(checkpoint_path(dir, s), *net, opt, CheckpointMeta{s, s});
  std::ofstream(checkpoint_path(dir, 50) + ".tmp") << "half written";
  REQUIRE_THROWS_WITH(require_new_run(run, "r", false, "test"),
                      Catch::Contains("test") && Catch::Contains("name") && Catch::Contains("--resume") &&
                          Catch::Contains("'r' whose folder " + run + " already holds checkpoints"));
  require_new_run(run, "r", true, "test");
  prune_checkpoints(dir, 0);  // 0 keeps all
  REQUIRE(list_checkpoints(dir).size() == 4);
  prune_checkpoints(dir, 2);
  const auto kept = list_checkpoints(dir);
  REQUIRE(kept.size() == 2);
  CHECK(kept[0].first == 30);
  CHECK(kept[1].first == 40);
  CHECK(fs::exists(checkpoint_path(dir, 50) + ".tmp"));  // not a checkpoint: left alone
  check_keep_checkpoints(0, "test");
  REQUIRE_THROWS_WITH(check_keep_checkpoints(-1, "cfg.yaml"), Catch::Contains("cfg.yaml") &&
                                                                  Catch::Contains("train.keep_checkpoints") &&
                                                                  Catch::Contains("-1"));
}

TEST_CASE("loading a checkpoint into another architecture or from a non-checkpoint fails clearly") {
  const std::string dir = cec::test::fresh_dir("test_tmp/train", "checkpoint_errors");
  Net net(4);
  torch::optim::AdamW opt(net->parameters());
  const std::string path = checkpoint_path(dir, 1);
  save_checkpoint(path, *net, opt, CheckpointMeta{1, 1});
  Net wider(6);
  REQUIRE_THROWS_WITH(load_model_weights(path, *wider), Catch::Contains(path) && Catch::Contains("a.weight") &&
                                                             Catch::Contains("[6, 3]") && Catch::Contains("[4, 3]"));
  const std::string junk = dir + "/step_00000009.pt";
  std::ofstream(junk) << "not a checkpoint";
  REQUIRE_THROWS_AS(load_model_weights(junk, *net), cec::InputError);
  REQUIRE_THROWS_WITH(load_model_weights(dir + "/none.pt", *net), Catch::Contains("no such file"));
}

TEST_CASE("a checkpoint of the pre-release block is refused naming the block") {
  // A file as the format-1 writer left it: the format tag, then the model's tensors.
  const std::string dir = cec::test::fresh_dir("test_tmp/train", "pre_release");
  const std::string path = dir + "/step_00000001.pt";
  Net net(4);
  {
    torch::serialize::OutputArchive ar;
    ar.write("format", c10::IValue(std::string("cec-checkpoint-1")));
    ar.save_to(path);
  }
  REQUIRE_THROWS_AS(load_model_weights(path, *net), cec::InputError);
  REQUIRE_THROWS_WITH(load_model_weights(path, *net), Catch::Contains(path) && Catch::Contains("cec-checkpoint-2") &&
                                                          Catch::Contains("pre-release block") &&
                                                          Catch::Contains("retrain"));
}

TEST_CASE("a checkpoint with one damaged byte in a tensor is refused, not loaded with a wrong weight") {
  // LibTorch's reader skips the zip's CRC-32s: before core::read_verified_archive this loaded with
  // the flipped weight (found by fuzz_checkpoint, docs/reliability.md).
  const std::string dir = cec::test::fresh_dir("test_tmp/train", "checkpoint_damage");
  Net net(4);
  torch::NoGradGuard no_grad;
  net->a->weight.fill_(1234.5678f);  // a byte pattern to find in the file
  torch::optim::AdamW opt(net->parameters());
  const std::string path = checkpoint_path(dir, 1);
  save_checkpoint(path, *net, opt, CheckpointMeta{1, 1});
  std::string bytes = cec::core::read_text(path);
  const float v = 1234.5678f;
  const size_t at = bytes.find(std::string(reinterpret_cast<const char*>(&v), sizeof v));
  REQUIRE(at != std::string::npos);
  bytes[at + 1] = static_cast<char>(bytes[at + 1] ^ 0x10);
  cec::core::atomic_write_text(path, bytes);
  Net other(4);
  REQUIRE_THROWS_AS(load_model_weights(path, *other), cec::InputError);
  REQUIRE_THROWS_WITH(load_checkpoint(path, *other, &opt),
                      Catch::Contains(path) && Catch::Contains("zip entry 'archive/data/") &&
                          Catch::Contains("the file is damaged"));
  // Truncated anywhere: an input error naming the file.
  const std::string whole = cec::core::read_text(checkpoint_path(dir, 1));
  for (size_t keep : {size_t{0}, size_t{10}, whole.size() / 3, whole.size() - 1}) {
    cec::core::atomic_write_text(path, whole.substr(0, keep));
    INFO(keep);
    REQUIRE_THROWS_AS(load_model_weights(path, *other), cec::InputError);
  }
}
