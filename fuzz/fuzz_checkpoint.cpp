// The training checkpoint readers (cec/train/checkpoint): a corrupt step_*.pt loaded into the
// synthetic config's policy and AdamW (`cec train --resume`), its weights alone (`cec eval`,
// `cec export`) and its digest (`cec checkpoint info`).
#include "cec/config/train_config_file.h"
#include "cec/train/checkpoint.h"
#include "fuzz_util.h"
#include "models/cec_policy.h"

namespace {
cec::train::TrainConfig& config() {
  static cec::train::TrainConfig c =
      cec::config::load_train_config(cec::fuzz::source_dir() + "/scripts/configs/train_synthetic.yaml", {});
  return c;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cec::fuzz::init();
  (void)config();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file = cec::fuzz::fresh_dir() + "/step_00000001.pt";
  cec::fuzz::write_file(file, data, size);
  cec::models::CecPolicy policy(config().policy);
  torch::optim::AdamW optimizer(policy->parameters(), torch::optim::AdamWOptions(1e-3));
  cec::fuzz::expect_clear_error(file, [&] { (void)cec::train::load_checkpoint(file, *policy, &optimizer); });
  cec::fuzz::expect_clear_error(file, [&] { cec::train::load_model_weights(file, *policy); });
  cec::fuzz::expect_clear_error(file, [&] { (void)cec::train::digest_checkpoint(file); });
  return 0;
}
