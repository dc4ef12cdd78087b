// The key=value overrides of every command (cec/config/yaml_bind apply_override and the binding
// after it): the input's first byte picks a shipped config, the rest is one override per line,
// applied to it as the command line would.
#include <sstream>

#include "fuzz_config_read.h"
#include "fuzz_util.h"

namespace {
struct Base {
  int kind;
  const char* file;
};
const Base kBases[] = {
    {0, "scripts/configs/train_synthetic.yaml"}, {0, "scripts/configs/train_goal_maze_td.yaml"},
    {0, "scripts/configs/train_bc_rnn_lift.yaml"}, {0, "scripts/configs/train_dt_goal_maze_md.yaml"},
    {1, "scripts/configs/ppo_goal_maze_cpu.yaml"}, {2, "scripts/configs/eval_goal_maze_cpu.yaml"},
    {2, "scripts/configs/eval_lift.yaml"},
};
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cec::fuzz::init();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const Base& base = kBases[data[0] % (sizeof(kBases) / sizeof(kBases[0]))];
  std::vector<std::string> overrides;
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  for (std::string line; std::getline(lines, line);) overrides.push_back(line);
  const std::string file = cec::fuzz::source_dir() + "/" + base.file;
  cec::fuzz::expect_clear_error(file, [&] { cec::fuzz::read_config(base.kind, file, overrides); });
  return 0;
}
