// The trainer: one step per batch at the scheduled rate, a non-finite loss stops training naming
// the step and the sources, and a run killed with SIGKILL resumes to bitwise the same parameters.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "cec/core/error.h"
#include "cec/core/grad_norm.h"
#include "cec/train/batch_loss.h"
#include "cec/train/checkpoint.h"
#include "cec/train/schedule.h"
#include "cec/train/trainer.h"
#include "../cli_run.h"
#include "train_fixtures.h"

extern char** environ;

using cec::models::CecPolicy;
using cec::train::batch_loss;
using cec::train::SyntheticSource;
using cec::train::Trainer;
using cec::train::TrainerOptions;
using namespace train_test;

namespace {
TrainerOptions tiny_trainer(int64_t steps) {
  TrainerOptions o;
  o.lr = 3e-3;
  o.warmup_steps = 3;
  o.warmup_from = 1e-4;
  o.total_steps = steps;
  o.min_lr = 1e-4;
  o.log_every = 1;
  o.checkpoint_every = 4;
  o.seed = 5;
  return o;
}

CecPolicy make_policy(uint64_t init_seed) {
  torch::manual_seed(init_seed);
  return CecPolicy(tiny_policy());
}

// A source that hands out a poisoned batch (a NaN observation) as its `bad`-th batch (1-based).
class PoisonedSource : public cec::data::BatchSource {
 public:
  PoisonedSource(int64_t bad) : inner_(tiny_source(3)), bad_(bad) {}
  cec::data::Batch next() override {
    auto batch = inner_.next();
    if (++served_ == bad_) batch.obs["state"][1][2][0] = std::nanf("");
    return batch;
  }
  std::string state() const override { return inner_.state(); }
  void set_state(const std::string& s) override { inner_.set_state(s); }

 private:
  SyntheticSource inner_;
  int64_t bad_, served_ = 0;
};

std::vector<std::string> csv_rows(const std::string& path) {
  std::istringstream in(cec::core::read_text(path));
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  return rows;
}

// step,loss,lr,grad_norm: the deterministic columns of a metrics row.
std::string deterministic_part(const std::string& row) {
  size_t pos = 0;
  for (int i = 0; i < 4; ++i) pos = row.find(',', pos) + 1;
  return row.substr(0, pos);
}

// Runs this test binary's hidden child test case with the given environment additions.
pid_t spawn_child(const std::vector<std::string>& env_add, const std::string& log_path) {
  std::vector<std::string> env_strings(env_add);
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::string exe = "/proc/self/exe", name = "trainer child for the kill test";
  std::vector<char*> argv{exe.data(), name.data(), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  REQUIRE(rc == 0);
  return pid;
}
}  // namespace

TEST_CASE("a training step applies AdamW at the scheduled rate and lowers the loss on its batch") {
  CecPolicy policy = make_policy(1);
  auto opts = tiny_trainer(20);
  opts.weight_decay = 0.1;
  Trainer trainer(policy, opts, fresh_dir("trainer_step"));
  SyntheticSource src(tiny_source());
  const auto batch = src.next();
  const auto before = batch_loss(*policy, batch, true, torch::kCPU, nullptr).loss.item<double>();
  // The rates by hand: linear warm-up over 3 steps from 1e-4 to 3e-3, then a cosine over the
  // remaining 17 steps to 1e-4: step 4's is 1e-4 + 0.5 * 2.9e-3 * (1 + cos(pi / 17)).
  const double rates[] = {1e-4, 1e-4 + 2.9e-3 / 3, 1e-4 + 2 * 2.9e-3 / 3, 3e-3,
                          1e-4 + 0.5 * 2.9e-3 * (1 + std::cos(M_PI / 17))};
  std::vector<torch::Tensor> theta0;
  for (const auto& p : policy->parameters()) theta0.push_back(p.detach().clone());
  for (int64_t s = 0; s < 5; ++s) {
    const auto st = trainer.step(batch);
    REQUIRE(st.step == s + 1);
    REQUIRE(st.lr == Approx(rates[s]).epsilon(1e-12));
    REQUIRE(trainer.optimizer().param_groups()[0].options().get_lr() == st.lr);
    if (s == 0) {
      // AdamW's first step by hand: the moments' bias corrections leave m = g and v = g^2, so
      // theta1 = theta0 * (1 - lr * wd) - lr * g / (|g| + 1e-8) (decoupled weight decay, LibTorch's
      // default eps), g the clipped gradient the step left on the parameter.
      double worst = 0;
      const auto params = policy->parameters();
      for (size_t i = 0; i < params.size(); ++i) {
        const auto g = params[i].grad();
        REQUIRE(g.defined());
        const auto expect = theta0[i] * (1 - st.lr * 0.1) - st.lr * g / (g.abs() + 1e-8);
        worst = std::max(worst, (params[i].detach() - expect).abs().max().item<double>());
      }
      CHECK(worst < 1e-7);
    }
    REQUIRE(std::isfinite(st.grad_norm));
    REQUIRE(st.tokens == batch.mask.sum().item<int64_t>());
  }
  const auto after = batch_loss(*policy, batch, true, torch::kCPU, nullptr).loss.item<double>();
  REQUIRE(after < before);
}

TEST_CASE("gradient clipping bounds the global gradient norm") {
  CecPolicy policy = make_policy(1);
  auto opts = tiny_trainer(20);
  opts.grad_clip = 1e-3;
  Trainer trainer(policy, opts, fresh_dir("trainer_clip"));
  SyntheticSource src(tiny_source());
  const auto st = trainer.step(src.next());
  REQUIRE(st.grad_norm > 1e-3);  // the reported norm is the one before clipping
  double sq = 0;
  for (const auto& p : policy->parameters())
    if (p.grad().defined()) sq += p.grad().pow(2).sum().item<double>();
  REQUIRE(std::sqrt(sq) == Approx(1e-3).epsilon(1e-3));
}

TEST_CASE("a non-finite loss stops training with the step and the batch sources named") {
  const std::string dir = fresh_dir("trainer_nan");
  CecPolicy policy = make_policy(1);
  Trainer trainer(policy, tiny_trainer(10), dir);
  PoisonedSource src(3);
  std::vector<torch::Tensor> at_step2;
  std::string message;
  try {
    trainer.run(src, [&](const cec::train::StepStats& st) {
      if (st.step == 2)
        for (const auto& p : policy->parameters()) at_step2.push_back(p.detach().clone());
    });
  } catch (const cec::Error& e) {
    message = e.what();
  }
  INFO(message);
  REQUIRE_THAT(message, Catch::Contains("step 3") && Catch::Contains("non-finite loss") &&
                            Catch::Contains("synthetic seed 3 sequence 4") &&
                            Catch::Contains("synthetic seed 3 sequence 5"));
  REQUIRE(trainer.steps_done() == 2);
  // The poisoned batch changed no parameter, and the rows of the good steps are on disk.
  const auto params = policy->parameters();
  for (size_t i = 0; i < params.size(); ++i) REQUIRE(torch::equal(params[i], at_step2[i]));
  REQUIRE(csv_rows(dir + "/metrics.csv").size() == 3);
}

TEST_CASE("run writes metrics rows and checkpoints, keeping the newest ones") {
  const std::string dir = fresh_dir("trainer_run");
  auto opts = tiny_trainer(10);
  opts.log_every = 3;
  opts.checkpoint_every = 3;
  opts.keep_checkpoints = 2;
  Trainer trainer(make_policy(1), opts, dir);
  SyntheticSource src(tiny_source());
  trainer.run(src);
  const auto rows = csv_rows(dir + "/metrics.csv");
  REQUIRE(rows.size() == 5);  // header, steps 3, 6, 9 and the final 10
  REQUIRE(rows[0] == cec::train::MetricsLog::kHeader);
  REQUIRE(rows[4].rfind("10,", 0) == 0);
  const auto ckpts = cec::train::list_checkpoints(dir + "/checkpoints");
  REQUIRE(ckpts.size() == 2);
  REQUIRE(ckpts[0].first == 9);
  REQUIRE(ckpts[1].first == 10);
}

// Not run by default: the child process of the next test. Trains into CEC_TRAIN_CHILD_DIR and
// either kills itself with SIGKILL once step CEC_TRAIN_CHILD_KILL_AT is done, or (kill step 0)
// trains slowly until its parent kills it.
TEST_CASE("trainer child for the kill test", "[.]") {
  const char* dir = std::getenv("CEC_TRAIN_CHILD_DIR");
  const char* kill_at = std::getenv("CEC_TRAIN_CHILD_KILL_AT");
  const char* steps = std::getenv("CEC_TRAIN_CHILD_STEPS");
  if (!dir || !kill_at || !steps) return;
  const int64_t kill_step = std::atoll(kill_at);
  Trainer trainer(make_policy(1), tiny_trainer(std::atoll(steps)), dir);
  SyntheticSource src(tiny_source());
  trainer.run(src, [&](const cec::train::StepStats& st) {
    if (kill_step > 0 && st.step == kill_step) ::raise(SIGKILL);
  });
}

TEST_CASE("training N steps straight equals training, SIGKILL, and resume (bitwise)") {
  const int64_t N = 14;
  // The uninterrupted run.
  const std::string straight_dir = fresh_dir("kill_straight");
  CecPolicy straight = make_policy(1);
  {
    Trainer trainer(straight, tiny_trainer(N), straight_dir);
    SyntheticSource src(tiny_source());
    trainer.run(src);
  }
  const auto straight_rows = csv_rows(straight_dir + "/metrics.csv");
  REQUIRE(straight_rows.size() == N + 1);

  auto resume_and_compare = [&](const std::string& dir) {
    // Different initial weights and a fresh source: everything must come from the checkpoint.
    CecPolicy resumed = make_policy(2);
    REQUIRE_FALSE(same_parameters(*resumed, *straight));
    Trainer trainer(resumed, tiny_trainer(N), dir);
    SyntheticSource src(tiny_source());
    REQUIRE(trainer.resume(src));
    const int64_t from = trainer.steps_done();
    trainer.run(src);
    REQUIRE(trainer.steps_done() == N);
    REQUIRE(same_parameters(*resumed, *straight));
    // Same losses, rates and gradient norms at every step, each step logged once.
    const auto rows = csv_rows(dir + "/metrics.csv");
    REQUIRE(rows.size() == straight_rows.size());
    for (size_t i = 0; i < rows.size(); ++i) REQUIRE(deterministic_part(rows[i]) == deterministic_part(straight_rows[i]));
    return from;
  };

  SECTION("killed right after a step between two checkpoints") {
    const std::string dir = fresh_dir("kill_at_step");
    const pid_t pid = spawn_child({"CEC_TRAIN_CHILD_DIR=" + dir, "CEC_TRAIN_CHILD_KILL_AT=10",
                                   "CEC_TRAIN_CHILD_STEPS=" + std::to_string(N)},
                                  dir + ".log");
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    REQUIRE(WIFSIGNALED(status));
    REQUIRE(WTERMSIG(status) == SIGKILL);
    REQUIRE(*cec::train::latest_checkpoint(dir + "/checkpoints") == cec::train::checkpoint_path(dir + "/checkpoints", 8));
    REQUIRE(csv_rows(dir + "/metrics.csv").size() == 11);  // rows 9 and 10 are redone on resume
    REQUIRE(resume_and_compare(dir) == 8);
  }

  SECTION("killed from outside at whatever moment it is in after the first checkpoint") {
    const std::string dir = fresh_dir("kill_outside");
    const pid_t pid = spawn_child({"CEC_TRAIN_CHILD_DIR=" + dir, "CEC_TRAIN_CHILD_KILL_AT=0",
                                   "CEC_TRAIN_CHILD_STEPS=" + std::to_string(N)},
                                  dir + ".log");
    const std::string first_ckpt = cec::train::checkpoint_path(dir + "/checkpoints", 4);
    int status = 0;
    bool exited = false;
    while (!cec::core::file_exists(first_ckpt)) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      ::usleep(2000);
    }
    if (!exited) {
      ::kill(pid, SIGKILL);
      REQUIRE(::waitpid(pid, &status, 0) == pid);
    }
    // A child that finished on its own before the kill resumes from its final checkpoint.
    INFO("child status " << status);
    REQUIRE((WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 0)));
    REQUIRE(resume_and_compare(dir) >= 4);
  }
}

TEST_CASE("the validation loss is logged on held-out batches and equals an independent computation") {
  const std::string dir = fresh_dir("trainer_validation");
  auto opts = tiny_trainer(6);
  opts.log_every = 4;
  opts.validate_every = 3;
  opts.validate_batches = 2;
  Trainer trainer(make_policy(1), opts, dir);
  // Batch i of the held-out stream: the (i+1)-th batch of a synthetic source of another seed.
  auto held_out = [](int64_t i) {
    SyntheticSource s(tiny_source(77));
    cec::data::Batch b;
    for (int64_t k = 0; k <= i; ++k) b = s.next();
    return b;
  };
  trainer.set_validation(held_out);
  SyntheticSource src(tiny_source());
  trainer.run(src);
  const auto rows = csv_rows(dir + "/metrics.csv");
  REQUIRE(rows.size() == 4);  // header, steps 3 (validation), 4 (log), 6 (final + validation)
  auto last_field = [](const std::string& row) { return row.substr(row.rfind(',') + 1); };
  CHECK(rows[1].rfind("3,", 0) == 0);
  CHECK_FALSE(last_field(rows[1]).empty());
  CHECK(rows[2].rfind("4,", 0) == 0);
  CHECK(last_field(rows[2]).empty());  // no validation at a plain logging step
  REQUIRE(rows[3].rfind("6,", 0) == 0);
  const double logged = std::stod(last_field(rows[3]));
  // Second code path: the valid-step-weighted NLL over the same two batches, in eval mode.
  auto& policy = trainer.policy();
  policy->eval();
  torch::NoGradGuard no_grad;
  double sum = 0;
  int64_t n = 0;
  for (int64_t i = 0; i < 2; ++i) {
    const auto bl = batch_loss(*policy, held_out(i), true, torch::kCPU, nullptr);
    sum += bl.loss.item<double>() * bl.valid_steps;
    n += bl.valid_steps;
  }
  CHECK(std::abs(logged - sum / n) < 1e-6 * std::max(1.0, std::abs(logged)));
  // Without validation batches the column stays empty and validation_loss() is NaN.
  Trainer plain(make_policy(1), opts, fresh_dir("trainer_no_validation"));
  CHECK(std::isnan(plain.validation_loss()));
}

namespace determinism {
// The loss and every parameter's gradient of one step with ATen at 1 and at 2 threads (OpenBLAS's
// pool left as it is: its thread split changes sgemm's rounding, see the CLI test below); the names
// of the gradients that differ (empty: bitwise equal).
std::string thread_dependence(const cec::models::CecPolicyOptions& po, const cec::train::SyntheticSourceOptions& so) {
  const auto batch = SyntheticSource(so).next();
  auto run = [&](int threads) {
    at::set_num_threads(threads);
    torch::manual_seed(7);
    CecPolicy policy(po);
    const auto bl = batch_loss(*policy, batch, true, torch::kCPU, nullptr);
    bl.loss.backward();
    std::vector<std::pair<std::string, torch::Tensor>> out{{"loss", bl.loss.detach().clone()}};
    for (const auto& p : policy->named_parameters()) out.emplace_back(p.key(), p.value().grad().clone());
    return out;
  };
  const int before = at::get_num_threads();
  const auto one = run(1), two = run(2);
  at::set_num_threads(before);
  std::string differ;
  for (size_t i = 0; i < one.size(); ++i)
    if (!torch::equal(one[i].second, two[i].second))
      differ += one[i].first + " (max " + std::to_string((one[i].second - two[i].second).abs().max().item<double>()) + ") ";
  return differ;
}
}  // namespace determinism

TEST_CASE("one training step's loss and gradients do not depend on the thread count", "[determinism]") {
  // Large enough that ATen's reductions and the band attention split work between threads: the
  // [batch, chunk, width] activations hold 16 * 48 * 64 = 49,152 values, above ATen's grain of
  // 32,768. Low-dim observations, then the maze's symbolic view through its convolutions at the
  // quickstart's shapes (batch 8 x chunks of 200, context 200, memory 400).
  auto po = tiny_policy(48, 48);
  po.txl().hidden(64).heads(4).memory_size(96);
  auto so = tiny_source(3);
  so.batch_size = 16;
  so.chunk_len = 48;
  const std::string low_dim = determinism::thread_dependence(po, so);
  INFO("low-dim, differ: " << low_dim);
  CHECK(low_dim.empty());
  po.observations({{"symbolic", {4, 9, 9}, cec::core::DType::kUInt8}}).encoder(cec::models::EncoderKind::kSymbolic);
  po.symbolic().channels({16, 32}).out_dim(64);
  po.txl().context_len(200).memory_size(400);
  so.chunk_len = 200;
  so.batch_size = 8;
  so.image_key = "symbolic";
  so.image_channels = 4;
  so.image_height = 9;
  so.image_width = 9;
  const std::string symbolic = determinism::thread_dependence(po, so);
  INFO("symbolic, differ: " << symbolic);
  CHECK(symbolic.empty());
}

TEST_CASE("gradient norms: the fixed-order sum of squares against a serial sum, the same for any thread count",
          "[determinism]") {
  torch::manual_seed(3);
  const auto t = torch::randn({1000, 331}) * 0.01;  // 331,000 values: ATen would split it by thread
  long double serial = 0;
  const auto acc = t.to(torch::kFloat64).contiguous();
  for (int64_t i = 0; i < acc.numel(); ++i) serial += static_cast<long double>(acc.data_ptr<double>()[i]) * acc.data_ptr<double>()[i];
  const int before = at::get_num_threads();
  at::set_num_threads(1);
  const double one = cec::core::sum_of_squares(t);
  at::set_num_threads(2);
  const double two = cec::core::sum_of_squares(t);
  at::set_num_threads(before);
  CHECK(one == two);
  CHECK(one == Approx(static_cast<double>(serial)).epsilon(1e-12));
  // Clipping: LibTorch's rule (scale by max / (total + 1e-6) when below 1), total before clipping.
  auto a = torch::ones({3}, torch::requires_grad()), b = torch::ones({4}, torch::requires_grad());
  a.mutable_grad() = torch::full({3}, 2.0);
  b.mutable_grad() = torch::full({4}, 1.0);
  const double total = cec::core::clip_grad_norm({a, b}, 1.0);  // sqrt(3 * 4 + 4) = 4
  CHECK(total == Approx(4.0));
  CHECK(a.grad()[0].item<double>() == Approx(2.0 / (4.0 + 1e-6)));
  CHECK(b.grad()[0].item<double>() == Approx(1.0 / (4.0 + 1e-6)));
  CHECK(cec::core::clip_grad_norm({a, b}, std::numeric_limits<double>::infinity()) == Approx(1.0).epsilon(1e-5));
  CHECK(a.grad()[0].item<double>() == Approx(2.0 / (4.0 + 1e-6)));  // infinity only measures
}

TEST_CASE("cec train: the same checksum with 1 and 2 threads when OpenBLAS's pool is fixed", "[determinism][cli]") {
  // ATen's threads (CEC_THREADS) do not change a training's bits (layer norm and gradient norm in a
  // fixed order); OpenBLAS's pool size does (its sgemm rounds differently per thread split), so it
  // is held at 1 here (OPENBLAS_NUM_THREADS, which cec keeps when set).
  const std::string exe = std::string(CEC_BINARY_DIR) + "/cec";
  const std::string runs = std::string(CEC_BINARY_DIR) + "/test_tmp/train/threads";
  auto checksum = [&](int threads) {
    const std::string name = "t" + std::to_string(threads);
    const auto r = cec::test::shell("rm -rf " + runs + "/" + name + " && OPENBLAS_NUM_THREADS=1 CEC_THREADS=" +
                                    std::to_string(threads) + " " + exe +
                                    " train scripts/configs/train_synthetic.yaml runs_dir=" + runs + " name=" + name +
                                    " train.steps=40 train.checkpoint_every=40 > /dev/null && " + exe +
                                    " checkpoint info " + runs + "/" + name);
    INFO(r.output);
    REQUIRE(r.code == 0);
    const auto at = r.output.find("\"checksum\": \"");
    REQUIRE(at != std::string::npos);
    return r.output.substr(at + 13, 16);
  };
  CHECK(checksum(1) == checksum(2));
}
