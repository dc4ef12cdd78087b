// The exported-policy reader of cec-run-policy (cec/export/runner/policy_file): a corrupt
// POLICY.pt loaded, its spec read and checked, then initial_state and one forward step on zero
// observations of the spec's shapes, as the runner's first step does.
#include "cec/export/runner/policy_file.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cec::fuzz::init();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file = cec::fuzz::fresh_dir() + "/policy.pt";
  cec::fuzz::write_file(file, data, size);
  cec::fuzz::expect_clear_error(file, [&] {
    cec::runner::LoadedPolicy p = cec::runner::load_policy_file(file);
    torch::NoGradGuard no_grad;
    const c10::IValue state = cec::runner::call_method(p.module, file, "initial_state", {int64_t{1}});
    c10::Dict<std::string, torch::Tensor> obs;
    for (size_t i = 0; i < p.spec.keys.size(); ++i) {
      std::vector<int64_t> shape{1};
      shape.insert(shape.end(), p.spec.shapes[i].begin(), p.spec.shapes[i].end());
      obs.insert(p.spec.keys[i], torch::zeros(shape, p.spec.dtypes[i] == "uint8" ? torch::kUInt8 : torch::kFloat32));
    }
    const torch::Tensor first = torch::ones({1}, torch::kBool);
    std::vector<c10::IValue> in =
        p.spec.baseline ? std::vector<c10::IValue>{obs, torch::zeros({1}), first, first, state}
                        : std::vector<c10::IValue>{obs, p.spec.uses_prev_action ? c10::IValue(torch::full({1}, -1, torch::kInt64))
                                                                                : c10::IValue(),
                                                   first, state};
    (void)cec::runner::call_method(p.module, file, "forward", std::move(in));
  });
  return 0;
}
