// Tests of cec/export/policy_export: the exported TorchScript module against the native policy.
#include <catch2/catch.hpp>
#include <torch/script.h>
#include <torch/torch.h>

#include "cec/export/policy_export.h"

using cec::models::CecPolicy;
using cec::models::CecPolicyOptions;

TEST_CASE("export: the module compiles for a small maze policy", "[export]") {
  CecPolicyOptions o;
  o.observations({{"symbolic", {4, 9, 9}, "uint8"}}).encoder("symbolic");
  o.symbolic().channels({8}).out_dim(16);
  o.txl().hidden(20).layers(2).heads(4).pointwise_ratio(3).context_len(4).memory_size(12);
  o.categorical().hidden(16);
  CecPolicy policy(o);
  auto m = cec::exporting::export_policy(*policy);
  REQUIRE(m.find_method("forward"));
}
