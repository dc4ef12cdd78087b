// Tests of cec/export/policy_export: the exported TorchScript module against the native policy
// (actions, distribution parameters, memory), input errors, save/load, Python's torch.jit.load.
#include <catch2/catch.hpp>
#include <torch/script.h>
#include <torch/torch.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cec/export/policy_export.h"
#include "export/fixtures.h"
#include "test_paths.h"
#include "python_torch.h"
#include "skip.h"

namespace fs = std::filesystem;
using cec::exporting::export_policy;
using cec::models::CecPolicy;
using cec::models::CecPolicyOptions;
using cec::models::HeadParams;
using cec::models::ObsMap;
using cec::models::PolicyState;
using namespace cec::export_test;

namespace {

torch::Tensor linearize(const torch::Tensor& ring, int64_t offset) {
  const int64_t m = ring.size(1);
  return torch::cat({ring.narrow(1, offset, m - offset), ring.narrow(1, 0, offset)}, 1);
}

double max_diff(const torch::Tensor& a, const torch::Tensor& b) {
  REQUIRE(a.sizes() == b.sizes());
  return (a.to(torch::kFloat64) - b.to(torch::kFloat64)).abs().max().item<double>();
}

// The deterministic action of the export's semantics from native parameters: argmax, or the mean
// of the most likely mode.
torch::Tensor native_action(const HeadParams& p) {
  if (p.is_categorical()) return p.logits_na.argmax(-1);
  const auto mode = p.mix_logits_nk.argmax(-1);
  const int64_t n = p.means_nka.size(0), a = p.means_nka.size(2);
  return p.means_nka.gather(1, mode.view({n, 1, 1}).expand({n, 1, a})).squeeze(1);
}

// Gap between the best and the second best logit per row: where it is below the numerical noise
// an argmax may legitimately differ between two correct implementations.
torch::Tensor top_gap(const torch::Tensor& logits) {
  const auto top = std::get<0>(logits.topk(2, -1));
  return top.select(-1, 0) - top.select(-1, 1);
}

struct Comparison {
  double params = 0, memory = 0, step_path = 0, step_memory = 0, actions = 0;
  int64_t steps = 0, action_mismatches = 0, close_calls = 0, resets = 0;
};

// Runs the exported module and the native policy side by side for `steps` steps of B runs. The
// reference is the native fp32 chunk path forward() with T = 1 (its memory comes back linearised,
// oldest slot first); the native one-step path step() is compared too (fp32 at these sizes). Runs
// restart (first = true, previous action -1) at staggered times so that every row crosses
// several boundaries (every restart_period steps per row), and the memory wraps around its ring.
Comparison compare(CecPolicy& policy, int64_t steps, int64_t B, uint64_t seed, int64_t restart_period = 277) {
  torch::manual_seed(seed);
  policy->eval();
  torch::NoGradGuard no_grad;
  auto m = export_policy(*policy);
  const bool discrete = policy->action_spec().discrete;
  const bool uses_prev = policy->options().use_prev_action();
  PolicyState ref = policy->initial_state(B), fast = policy->initial_state(B);
  c10::IValue ex = m.run_method("initial_state", B);
  torch::Tensor prev = torch::full({B}, -1, torch::kInt64);
  Comparison c;
  for (int64_t t = 0; t < steps; ++t) {
    torch::Tensor first = torch::zeros({B}, torch::kBool);
    for (int64_t b = 0; b < B; ++b)
      if (t == 0 || (t + 131 * b) % restart_period == 0) {
        first[b] = true;
        prev[b] = -1;
        c.resets += t > 0;
      }
    const ObsMap obs = random_obs(policy, B);
    ObsMap obs_bt;
    for (const auto& [k, v] : obs) obs_bt[k] = v.unsqueeze(1);
    auto out = policy->forward(obs_bt, uses_prev ? prev.unsqueeze(1) : torch::Tensor(), first.unsqueeze(1), ref);
    ref = out.state;
    HeadParams p;
    if (discrete) p.logits_na = out.params.logits_na.squeeze(1);
    else {
      p.means_nka = out.params.means_nka.squeeze(1);
      p.scales_nka = out.params.scales_nka.squeeze(1);
      p.mix_logits_nk = out.params.mix_logits_nk.squeeze(1);
    }
    const HeadParams q = policy->step(obs, uses_prev ? prev : torch::Tensor(), first, fast);

    auto res = m.run_method("distribution", to_dict(obs), uses_prev ? c10::IValue(prev) : c10::IValue(), first, ex)
                   .toTuple();
    const auto params = res->elements()[0].toGenericDict();
    ex = res->elements()[1];
    const auto action = m.run_method("action_of", params).toTensor();
    auto get = [&](const char* k) { return params.at(k).toTensor(); };
    if (discrete) {
      c.params = std::max(c.params, max_diff(get("logits"), p.logits_na));
      c.step_path = std::max(c.step_path, max_diff(q.logits_na, p.logits_na));
    } else {
      c.params = std::max({c.params, max_diff(get("means"), p.means_nka), max_diff(get("scales"), p.scales_nka),
                           max_diff(get("mix_logits"), p.mix_logits_nk)});
      c.step_path = std::max({c.step_path, max_diff(q.means_nka, p.means_nka), max_diff(q.mix_logits_nk, p.mix_logits_nk)});
    }
    const auto want = native_action(p);
    const auto gap = top_gap(discrete ? p.logits_na : p.mix_logits_nk);
    for (int64_t b = 0; b < B; ++b) {
      if (gap[b].item<double>() < 1e-4) {
        ++c.close_calls;
        continue;
      }
      if (discrete) c.action_mismatches += action[b].item<int64_t>() != want[b].item<int64_t>();
      else c.actions = std::max(c.actions, max_diff(action[b], want[b]));
    }

    // Memory: the export's ring buffer, rotated oldest-first, against forward()'s memory, and
    // slot for slot against step()'s ring (same layout).
    const auto s = cec::exporting::from_state_dict(c10::impl::toTypedDict<std::string, torch::Tensor>(ex.toGenericDict()));
    REQUIRE(s.offset == fast.txl.offset);
    for (size_t l = 0; l < s.k_bmd.size(); ++l) {
      c.memory = std::max({c.memory, max_diff(linearize(s.k_bmd[l], s.offset), ref.txl.k_bmd[l]),
                           max_diff(linearize(s.v_bmd[l], s.offset), ref.txl.v_bmd[l])});
      c.step_memory = std::max({c.step_memory, max_diff(s.k_bmd[l], fast.txl.k_bmd[l]),
                                max_diff(s.v_bmd[l], fast.txl.v_bmd[l])});
    }
    REQUIRE(torch::equal(linearize(s.valid_bm, s.offset), ref.txl.valid_bm));
    REQUIRE(torch::equal(s.valid_bm, fast.txl.valid_bm));
    if (discrete) prev = want.clone();
    ++c.steps;
  }
  return c;
}

// fp32_step_path: the native step() ran in fp32 (the small test sizes); at the presets' widths it
// reads fp16 weights, and its difference is only reported.
void check_close(const Comparison& c, bool fp32_step_path = true, int64_t min_resets = 4) {
  if (std::getenv("CEC_TEST_VERBOSE"))
    std::printf("steps %lld: params %.3g, memory %.3g, native step path %.3g (memory %.3g), continuous actions %.3g, "
                "argmax mismatches %lld, near-ties %lld, restarts %lld\n",
                static_cast<long long>(c.steps), c.params, c.memory, c.step_path, c.step_memory, c.actions,
                static_cast<long long>(c.action_mismatches), static_cast<long long>(c.close_calls),
                static_cast<long long>(c.resets));
  INFO("max |params diff| " << c.params << ", memory " << c.memory << ", native step path " << c.step_path
                             << " (memory " << c.step_memory << ")"
                             << ", continuous actions " << c.actions << ", argmax near-ties skipped " << c.close_calls
                             << ", run restarts " << c.resets);
  CHECK(c.params < 1e-5);
  CHECK(c.memory < 1e-5);
  CHECK(c.actions < 1e-5);
  if (fp32_step_path) {
    CHECK(c.step_path < 1e-5);
    CHECK(c.step_memory < 1e-5);
  }
  CHECK(c.action_mismatches == 0);
  CHECK(c.close_calls < c.steps / 50 + 1);
  CHECK(c.resets >= min_resets);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("maze (symbolic encoder) matches the native policy over 1000 steps", "[export]") {
  CecPolicy policy(small_maze("symbolic"));
  check_close(compare(policy, 1000, 2, 1));
}

TEST_CASE("maze (IMPALA encoder) matches the native policy", "[export]") {
  CecPolicy policy(small_maze("impala"));
  check_close(compare(policy, 400, 2, 2, 97));
}

// The manip preset's 1000-step run uses its low-dim keys only (GMM head, Transformer-XL, low-dim
// concatenation); the ResNet-18 camera encoder costs ~5 ms a call even on tiny images, so the
// runs with cameras are shorter.
TEST_CASE("manip (low-dim keys, GMM) matches the native policy over 1000 steps", "[export]") {
  CecPolicy policy(small_manip("batch", 0));
  check_close(compare(policy, 1000, 2, 3));
}

TEST_CASE("manip (ResNet-18 + spatial softmax camera, BatchNorm, GMM) matches the native policy", "[export]") {
  CecPolicy policy(small_manip("batch"));
  randomise_norms(policy);
  check_close(compare(policy, 100, 2, 4, 23));
}

TEST_CASE("manip with two 84x84 cameras and GroupNorm matches the native policy", "[export]") {
  CecPolicy policy(small_manip("group", 2, 84, 76));
  randomise_norms(policy);
  check_close(compare(policy, 25, 1, 5, 6));
}

// The paper presets at full size (IMPALA 3x72x96 + TXL 256/4 layers/memory 500; two ResNet-18
// cameras 84x84 + TXL 400/2 layers/memory 200 + GMM) for a few steps, against forward().
TEST_CASE("the maze and manip presets at full size match forward()", "[export]") {
  CecPolicy maze(CecPolicyOptions::maze());
  spread_logits(maze);
  check_close(compare(maze, 12, 1, 6, 5), false, 2);
  CecPolicy manip(CecPolicyOptions::manip());
  randomise_norms(manip);
  check_close(compare(manip, 6, 1, 7, 2), false, 2);
}

TEST_CASE("forward leaves its input state alone, step_inplace gives the same steps in place", "[export]") {
  torch::NoGradGuard no_grad;
  CecPolicy policy(small_maze("symbolic"));
  policy->eval();
  auto m = export_policy(*policy);
  auto step_inplace = m.get_method("step_inplace");
  c10::IValue pure = m.run_method("initial_state", int64_t{2}), inplace = m.run_method("initial_state", int64_t{2});
  torch::Tensor prev = torch::full({2}, -1, torch::kInt64);
  for (int t = 0; t < 60; ++t) {
    const Dict obs = to_dict(random_obs(policy, 2));
    const auto first = torch::full({2}, t == 0, torch::kBool);
    const auto before = cec::exporting::from_state_dict(
        c10::impl::toTypedDict<std::string, torch::Tensor>(pure.toGenericDict())).clone();
    auto a = m.forward({obs, prev, first, pure}).toTuple();
    const auto after = cec::exporting::from_state_dict(
        c10::impl::toTypedDict<std::string, torch::Tensor>(pure.toGenericDict()));
    REQUIRE(after.offset == before.offset);
    REQUIRE(torch::equal(after.k_bmd[0], before.k_bmd[0]));
    REQUIRE(torch::equal(after.valid_bm, before.valid_bm));
    const auto k_in = inplace.toGenericDict().at("k_1").toTensor();
    auto b = step_inplace({obs, prev, first, inplace}).toTuple();
    CHECK(b->elements()[1].toGenericDict().at("k_1").toTensor().data_ptr() == k_in.data_ptr());
    REQUIRE(torch::equal(a->elements()[0].toTensor(), b->elements()[0].toTensor()));
    pure = a->elements()[1];
    inplace = b->elements()[1];
    prev = a->elements()[0].toTensor();
  }
  const auto s1 = cec::exporting::from_state_dict(c10::impl::toTypedDict<std::string, torch::Tensor>(pure.toGenericDict()));
  const auto s2 = cec::exporting::from_state_dict(c10::impl::toTypedDict<std::string, torch::Tensor>(inplace.toGenericDict()));
  CHECK(s1.offset == s2.offset);
  CHECK(torch::equal(s1.k_bmd[1], s2.k_bmd[1]));
}

TEST_CASE("wrong keys, shapes and dtypes name the expected spec", "[export]") {
  torch::NoGradGuard no_grad;
  CecPolicy maze(small_maze("symbolic"));
  auto m = export_policy(*maze);
  const int64_t B = 2;
  const auto state = m.run_method("initial_state", B);
  const auto prev = torch::full({B}, -1, torch::kInt64);
  const auto first = torch::ones({B}, torch::kBool);
  auto call = [&](const Dict& obs, const c10::IValue& p, const torch::Tensor& f, const c10::IValue& s) {
    return error_of([&] { m.forward({obs, p, f, s}); });
  };
  Dict ok;
  ok.insert("symbolic", torch::zeros({B, 4, 9, 9}, torch::kUInt8));
  CHECK(call(ok, prev, first, state).empty());

  Dict missing;
  missing.insert("rgb", torch::zeros({B, 3, 72, 96}, torch::kUInt8));
  auto e = call(missing, prev, first, state);
  CHECK_THAT(e, Catch::Contains("obs['symbolic']: expected a [B, 4, 9, 9] uint8 tensor") && Catch::Contains("no such key"));

  Dict shape;
  shape.insert("symbolic", torch::zeros({B, 4, 9, 8}, torch::kUInt8));
  e = call(shape, prev, first, state);
  CHECK_THAT(e, Catch::Contains("obs['symbolic']: expected a [B, 4, 9, 9] uint8 tensor with B = 2, found shape [2, 4, 9, 8]"));

  Dict dtype;
  dtype.insert("symbolic", torch::zeros({B, 4, 9, 9}));
  e = call(dtype, prev, first, state);
  CHECK_THAT(e, Catch::Contains("obs['symbolic']: expected a [B, 4, 9, 9] uint8 tensor") &&
                    Catch::Contains("found shape [2, 4, 9, 9] dtype float32"));

  e = call(ok, torch::full({B}, 7, torch::kInt64), first, state);
  CHECK_THAT(e, Catch::Contains("prev_action: expected a [B] int64 tensor in [-1, 7)") && Catch::Contains("values in [7, 7]"));
  e = call(ok, c10::IValue(), first, state);
  CHECK_THAT(e, Catch::Contains("prev_action: expected a [B] int64 tensor") && Catch::Contains("found None"));
  e = call(ok, prev, torch::ones({B}, torch::kInt64), state);
  CHECK_THAT(e, Catch::Contains("first: expected a [B] bool tensor") && Catch::Contains("dtype int64"));
  e = call(ok, prev, first, m.run_method("initial_state", int64_t{3}));
  CHECK_THAT(e, Catch::Contains("state['k_0']: expected a [B, 32, 20] float32 tensor with B = 2, found shape [3, 32, 20]"));

  CecPolicy manip(small_manip("batch"));
  auto mm = export_policy(*manip);
  Dict obs;
  obs.insert("agentview_image", torch::zeros({1, 3, 24, 24}, torch::kUInt8));
  obs.insert("robot0_eef_pos", torch::zeros({1, 3}, torch::kFloat64));
  obs.insert("robot0_eef_quat", torch::zeros({1, 4}));
  obs.insert("robot0_gripper_qpos", torch::zeros({1, 2}));
  e = error_of([&] { mm.forward({obs, c10::IValue(), torch::ones({1}, torch::kBool), mm.run_method("initial_state", int64_t{1})}); });
  CHECK_THAT(e, Catch::Contains("obs['robot0_eef_pos']: expected a [B, 3] float32 tensor with B = 1") &&
                    Catch::Contains("dtype float64"));
}

TEST_CASE("save -> torch::jit::load round trip keeps the metadata and the actions", "[export]") {
  torch::NoGradGuard no_grad;
  CecPolicy policy(small_manip("batch"));
  randomise_norms(policy);
  policy->eval();
  auto m = export_policy(*policy, {"", "unit test"});
  const auto dir = temp_dir("roundtrip");
  const auto path = (dir / "policy.pt").string();
  cec::exporting::save_exported(m, path);

  torch::jit::ExtraFilesMap extra{{cec::exporting::kMetadataFile, ""}};
  auto loaded = torch::jit::load(path, torch::kCPU, extra);
  const std::string meta = extra[cec::exporting::kMetadataFile];
  CHECK_THAT(meta, Catch::Contains("\"preset\": \"manip\"") && Catch::Contains("\"source\": \"unit test\"") &&
                       Catch::Contains("\"key\": \"agentview_image\"") && Catch::Contains("\"head\": \"gmm\"") &&
                       Catch::Contains("\"action_dim\": 7"));
  CHECK(loaded.attr("preset").toStringRef() == "manip");
  CHECK(loaded.attr("action_discrete").toBool() == false);
  CHECK(loaded.attr("obs_keys").toListRef().size() == 4);
  CHECK(loaded.attr("obs_shapes").toListRef()[0].toIntVector() == std::vector<int64_t>{3, 24, 24});
  std::string meta2;
  auto again = cec::exporting::load_exported(path, &meta2);
  CHECK(meta2 == meta);

  c10::IValue s1 = m.run_method("initial_state", int64_t{1}), s2 = loaded.run_method("initial_state", int64_t{1});
  for (int t = 0; t < 20; ++t) {
    const Dict obs = to_dict(random_obs(policy, 1));
    const auto first = torch::full({1}, t == 0, torch::kBool);
    auto r1 = m.forward({obs, c10::IValue(), first, s1}).toTuple();
    auto r2 = loaded.forward({obs, c10::IValue(), first, s2}).toTuple();
    s1 = r1->elements()[1];
    s2 = r2->elements()[1];
    REQUIRE(torch::equal(r1->elements()[0].toTensor(), r2->elements()[0].toTensor()));
  }
  CHECK_THAT(error_of([&] { cec::exporting::load_exported((dir / "nope.pt").string()); }), Catch::Contains("no such file"));
  fs::remove_all(dir);
}

// Deterministic inputs both the C++ side and tests/export/run_exported.py compute.
Dict formula_obs(const torch::jit::Module& m, int64_t t) {
  Dict d;
  const auto keys = m.attr("obs_keys").toListRef();
  const auto shapes = m.attr("obs_shapes").toListRef();
  const auto dtypes = m.attr("obs_dtypes").toListRef();
  for (size_t i = 0; i < keys.size(); ++i) {
    auto shape = shapes[i].toIntVector();
    shape.insert(shape.begin(), 1);
    int64_t n = 1;
    for (auto s : shape) n *= s;
    const auto idx = torch::arange(n, torch::kInt64);
    torch::Tensor x = dtypes[i].toStringRef() == "uint8"
                          ? ((idx * 31 + t * 17 + static_cast<int64_t>(i) * 7) % 256).to(torch::kUInt8)
                          : torch::sin(idx.to(torch::kFloat64) * 0.1 + static_cast<double>(t)).to(torch::kFloat32);
    d.insert(keys[i].toStringRef(), x.reshape(shape));
  }
  return d;
}

// Rows of numbers, one row per line.
std::vector<std::vector<double>> parse_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream in(line);
    std::vector<double> row;
    for (double v; in >> v;) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

TEST_CASE("Python's torch.jit.load gives the same actions", "[export][python]") {
  const std::string python = cec::test::python_with_torch();
  if (python.empty()) {
    CEC_SKIP("setup", "neither /usr/bin/python3 nor python3 can import torch (install python3-torch to run this check)");
  }
  torch::NoGradGuard no_grad;
  const auto dir = temp_dir("python");
  struct Case {
    bool manip;
    int64_t steps;
    std::string path, out;
    std::vector<std::vector<double>> want;
  };
  std::vector<Case> cases{{false, 60, "", "", {}}, {true, 20, "", "", {}}};
  std::string cmd = python + " " + std::string(CEC_SOURCE_DIR) + "/tests/export/run_exported.py";
  for (auto& c : cases) {
    CecPolicy policy(c.manip ? small_manip("batch") : small_maze("symbolic"));
    if (c.manip) randomise_norms(policy);
    policy->eval();
    c.path = (dir / (c.manip ? "manip.pt" : "maze.pt")).string();
    c.out = (dir / (c.manip ? "manip.txt" : "maze.txt")).string();
    cec::exporting::save_exported(export_policy(*policy), c.path);
    auto m = torch::jit::load(c.path);
    c10::IValue s = m.run_method("initial_state", int64_t{1});
    c10::IValue prev = c.manip ? c10::IValue() : c10::IValue(torch::full({1}, -1, torch::kInt64));
    for (int64_t t = 0; t < c.steps; ++t) {
      auto r = m.forward({formula_obs(m, t), prev, torch::full({1}, t == 0, torch::kBool), s}).toTuple();
      s = r->elements()[1];
      const auto a = r->elements()[0].toTensor();
      if (!c.manip) prev = a;
      const auto flat = a.reshape({-1}).to(torch::kFloat64).contiguous();
      c.want.emplace_back(flat.data_ptr<double>(), flat.data_ptr<double>() + flat.numel());
    }
    cmd += " " + c.path + " " + std::to_string(c.steps) + " " + c.out;
  }
  REQUIRE(std::system(cmd.c_str()) == 0);
  for (const auto& c : cases) {
    INFO((c.manip ? "manip" : "maze") << " policy");
    const auto got = parse_rows(read_text(c.out));
    REQUIRE(got.size() == c.want.size());
    double diff = 0;
    for (size_t t = 0; t < c.want.size(); ++t) {
      REQUIRE(got[t].size() == c.want[t].size());
      for (size_t j = 0; j < c.want[t].size(); ++j) diff = std::max(diff, std::abs(got[t][j] - c.want[t][j]));
    }
    CHECK(diff < 1e-5);
  }
  fs::remove_all(dir);
}
