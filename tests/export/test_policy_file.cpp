// cec-run-policy on files that are not what `cec export` writes: foreign modules with wrong
// metadata types or values, a forward of the wrong shape, a truncated file. Each must end in an
// input error naming the file and the attribute (exit 1), never LibTorch's internal assertion text
// or a signal (docs/reliability.md: fuzzing of cec-run-policy found the metadata type case).
#include <catch2/catch.hpp>
#include <torch/script.h>
#include <torch/torch.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "cec/export/policy_export.h"
#include "export/fixtures.h"
#include "test_paths.h"

using namespace cec::export_test;

namespace {

struct Meta {
  c10::IValue obs_keys = c10::List<std::string>({"symbolic"});
  c10::IValue obs_shapes = c10::List<c10::List<int64_t>>({c10::List<int64_t>({4, 9, 9})});
  c10::IValue obs_dtypes = c10::List<std::string>({"uint8"});
  int64_t n_actions = 7;  // goal_maze's
  // The forward's body (returns what the runner receives as (action, state)).
  std::string forward = "return (torch.zeros([1]).long(), state)";
};

// A hand-made TorchScript module with cec's metadata attributes (types taken from the values).
void write_module(const Meta& meta, const std::string& path) {
  torch::jit::Module m("__torch__.Foreign");
  m.register_attribute("obs_keys", meta.obs_keys.type(), meta.obs_keys);
  m.register_attribute("obs_shapes", meta.obs_shapes.type(), meta.obs_shapes);
  m.register_attribute("obs_dtypes", meta.obs_dtypes.type(), meta.obs_dtypes);
  m.register_attribute("action_discrete", c10::BoolType::get(), true);
  m.register_attribute("uses_prev_action", c10::BoolType::get(), false);
  m.register_attribute("n_actions", c10::IntType::get(), meta.n_actions);
  m.register_attribute("action_dim", c10::IntType::get(), int64_t{0});
  m.register_attribute("preset", c10::StringType::get(), std::string("native"));
  m.define(R"(
def initial_state(self, batch: int) -> Tensor:
    return torch.zeros([batch])
def forward(self, obs: Dict[str, Tensor], prev: Optional[Tensor], first: Tensor, state: Tensor):
    )" + meta.forward + "\n");
  m.save(path);
}

struct Outcome {
  int code;
  std::string text;
};

Outcome run_policy(const std::string& path) {
  const fs::path runner = fs::path(CEC_BINARY_DIR) / "cec-run-policy";
  REQUIRE(fs::exists(runner));
  const std::string out = path + ".out";
  const int status = std::system((runner.string() + " " + path + " --env goal_maze --difficulty 1 --episodes 1 --horizon 3 > " +
                                  out + " 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out)};
}

}  // namespace

TEST_CASE("cec-run-policy: a well-formed foreign module runs (the fixture is valid)", "[export][runner]") {
  const auto dir = temp_dir("policy_file_ok");
  const std::string path = (dir / "ok.pt").string();
  write_module(Meta{}, path);
  const Outcome o = run_policy(path);
  INFO(o.text);
  CHECK(o.code == 0);
  CHECK_THAT(o.text, Catch::Contains("summary: episodes 1"));
}

TEST_CASE("cec-run-policy: metadata of the wrong type or value is an input error naming the attribute", "[export][runner]") {
  const auto dir = temp_dir("policy_file_bad");
  const std::string path = (dir / "bad.pt").string();
  struct Case {
    const char* name;
    Meta meta;
    const char* message;
  };
  std::vector<Case> cases;
  Meta keys_int;
  keys_int.obs_keys = int64_t{3};
  cases.push_back({"obs_keys an integer", keys_int, "obs_keys: expected a list of strings, found a value of type Int"});
  Meta shapes_strings;
  shapes_strings.obs_shapes = c10::List<std::string>({"3x9x9"});
  cases.push_back({"obs_shapes strings", shapes_strings, "obs_shapes: expected a list of shapes (lists of integers)"});
  Meta negative;
  negative.obs_shapes = c10::List<c10::List<int64_t>>({c10::List<int64_t>({4, -9, 9})});
  cases.push_back({"a negative dim", negative, "obs_shapes: expected dims in [1, 4096], found -9"});
  Meta huge;
  huge.obs_shapes = c10::List<c10::List<int64_t>>({c10::List<int64_t>({4, int64_t{1} << 40, 9})});
  cases.push_back({"an absurd dim", huge, "obs_shapes: expected dims in [1, 4096], found 1099511627776"});
  Meta lengths;
  lengths.obs_dtypes = c10::List<std::string>({"uint8", "uint8"});
  cases.push_back({"lists of different lengths", lengths, "obs_shapes, obs_dtypes: expected one entry per key of obs_keys (1)"});
  Meta dtype;
  dtype.obs_dtypes = c10::List<std::string>({"complex128"});
  cases.push_back({"an unknown dtype", dtype, "obs_dtypes: expected uint8 or float32, found 'complex128'"});
  Meta actions;
  actions.n_actions = 0;
  cases.push_back({"no actions", actions, "n_actions: expected a count in [1, 1048576] for discrete actions, found 0"});
  Meta forward;
  forward.forward = "return state";
  cases.push_back({"forward returns a tensor", forward, "forward: expected an (action tensor, state) tuple, found a value of type Tensor"});
  for (const Case& c : cases) {
    SECTION(c.name) {
      write_module(c.meta, path);
      const Outcome o = run_policy(path);
      INFO(o.text);
      CHECK(o.code == 1);
      CHECK_THAT(o.text, Catch::Contains(path) && Catch::Contains(c.message));
    }
  }
}

TEST_CASE("cec-run-policy: a truncated or damaged export is an input error, not a signal or wrong weights", "[export][runner]") {
  const auto dir = temp_dir("policy_file_cut");
  const std::string good = (dir / "good.pt").string(), cut = (dir / "cut.pt").string();
  CecPolicy policy(small_maze("symbolic"));
  cec::exporting::save_exported(cec::exporting::export_policy(*policy), good);
  const std::string bytes = read_text(good);
  for (size_t keep : {size_t{0}, size_t{100}, bytes.size() / 2, bytes.size() - 30}) {
    std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(keep));
    const Outcome o = run_policy(cut);
    INFO(keep << " of " << bytes.size() << " bytes: " << o.text);
    CHECK(o.code == 1);
    CHECK_THAT(o.text, Catch::Contains(cut + ": expected a zip archive") &&
                           Catch::Contains("(a TorchScript file written by `cec export`)"));
  }
  // One flipped byte in the weights: refused before LibTorch reads it (LibTorch skips the CRCs).
  std::string damaged = bytes;
  damaged[bytes.size() / 3] = static_cast<char>(damaged[bytes.size() / 3] ^ 0x01);
  std::ofstream(cut, std::ios::binary).write(damaged.data(), static_cast<std::streamsize>(damaged.size()));
  const Outcome o = run_policy(cut);
  INFO(o.text);
  CHECK(o.code == 1);
  CHECK_THAT(o.text, Catch::Contains(cut + ": zip entry '") && Catch::Contains("the file is damaged"));
}
