// Tests of cec/export/options_json: every options field reaches the JSON, strings are escaped.
#include <catch2/catch.hpp>

#include "cec/export/options_json.h"

using cec::models::CecPolicyOptions;

TEST_CASE("options_json: the manip preset with nested options and specs", "[export]") {
  const auto o = CecPolicyOptions::manip();
  const std::string j = cec::exporting::options_json(o);
  CHECK_THAT(j, Catch::StartsWith("{\"observations\": [{\"key\": \"agentview_image\", \"shape\": [3, 84, 84], "
                                  "\"dtype\": \"uint8\"}"));
  CHECK_THAT(j, Catch::Contains("\"encoder\": \"manip\"") && Catch::Contains("\"use_prev_action\": false") &&
                    Catch::Contains("\"txl\": {\"hidden\": 400, \"layers\": 2, \"heads\": 8") &&
                    Catch::Contains("\"resnet\": {\"norm\": \"batch\"}") &&
                    Catch::Contains("\"gmm\": {\"action_dim\": 7, \"modes\": 5") &&
                    Catch::Contains("\"min_scale\": 0.0001"));
  CHECK(cec::exporting::action_spec_json(o.action_spec()) ==
        "{\"discrete\": false, \"action_dim\": 7, \"low\": -1, \"high\": 1}");
}

TEST_CASE("options_json: keys with quotes are escaped", "[export]") {
  const std::string j = cec::exporting::observation_spec_json({{"a\"b", {3}, cec::core::DType::kFloat32}});
  CHECK(j == "[{\"key\": \"a\\\"b\", \"shape\": [3], \"dtype\": \"float32\"}]");
  CHECK(cec::exporting::action_spec_json(CecPolicyOptions::maze().action_spec()) ==
        "{\"discrete\": true, \"n_actions\": 7}");
}
