// Config binding: nested options, overrides, unknown keys and wrong types named in the error.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "cec/baselines/baseline_config.h"
#include "cec/baselines/rc/at.h"
#include "cec/baselines/rc/dt.h"
#include "cec/baselines/robomimic/cql.h"
#include "cec/core/yaml_bind.h"
#include "models/cec_policy.h"

namespace {
struct Inner {
  int layers = 4;
  double lr = 5e-4;
  std::vector<int64_t> sizes{1, 2};
  template <class V>
  void fields(V& v) {
    v("layers", layers);
    v("lr", lr);
    v("sizes", sizes);
  }
};
struct Outer {
  std::string name = "run";
  bool resume = false;
  Inner model;
  template <class V>
  void fields(V& v) {
    v("name", name);
    v("resume", resume);
    v("model", model);
  }
};
Outer parse(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  YAML::Node root = YAML::Load(yaml);
  for (const auto& o : overrides) cec::config::apply_override(root, o);
  Outer out;
  cec::config::from_yaml(root, out, "", "test.yaml");
  return out;
}
}  // namespace

TEST_CASE("nested fields and defaults") {
  const Outer o = parse("name: a\nmodel:\n  layers: 2\n  sizes: [3, 4, 5]\n");
  REQUIRE(o.name == "a");
  REQUIRE(o.model.layers == 2);
  REQUIRE(o.model.lr == Approx(5e-4));
  REQUIRE(o.model.sizes == std::vector<int64_t>{3, 4, 5});
}

TEST_CASE("key.sub=value overrides, creating maps on the way") {
  const Outer o = parse("name: a\n", {"model.layers=8", "resume=true", "model.lr=1e-3"});
  REQUIRE(o.model.layers == 8);
  REQUIRE(o.resume);
  REQUIRE(o.model.lr == Approx(1e-3));
}

TEST_CASE("unknown key fails naming the key and listing valid ones") {
  REQUIRE_THROWS_WITH(parse("model:\n  layer: 2\n"),
                      Catch::Contains("model.layer") && Catch::Contains("layers, lr, sizes") &&
                          Catch::Contains("test.yaml"));
  REQUIRE_THROWS_WITH(parse("name: a\n", {"model.depth=3"}), Catch::Contains("model.depth"));
}

TEST_CASE("wrong type fails naming the key, the expected type and the value found") {
  REQUIRE_THROWS_WITH(parse("model:\n  layers: two\n"),
                      Catch::Contains("model.layers") && Catch::Contains("an integer") && Catch::Contains("two"));
  REQUIRE_THROWS_WITH(parse("model:\n  layers: 1.5\n"), Catch::Contains("model.layers"));
  REQUIRE_THROWS_WITH(parse("resume: maybe\n"), Catch::Contains("resume") && Catch::Contains("boolean"));
  REQUIRE_THROWS_WITH(parse("model: 3\n"), Catch::Contains("model") && Catch::Contains("mapping"));
}

TEST_CASE("to_yaml writes back what from_yaml reads") {
  const Outer a = parse("name: b\nmodel:\n  layers: 3\n");
  const YAML::Node n = cec::config::to_yaml(a);
  Outer b;
  cec::config::from_yaml(YAML::Load(cec::config::dump(n)), b, "", "dump");
  REQUIRE(b.name == "b");
  REQUIRE(b.model.layers == 3);
  REQUIRE(b.model.sizes == a.model.sizes);
}

TEST_CASE("non-finite floats survive a dump and a read (an unset target return is NaN)") {
  Outer o;
  o.model.lr = std::numeric_limits<double>::quiet_NaN();
  const std::string text = cec::config::dump(cec::config::to_yaml(o));
  REQUIRE(std::isnan(parse(text).model.lr));
  o.model.lr = -std::numeric_limits<double>::infinity();
  REQUIRE(parse(cec::config::dump(cec::config::to_yaml(o))).model.lr == -std::numeric_limits<double>::infinity());
  REQUIRE(parse("model: {lr: .inf}").model.lr == std::numeric_limits<double>::infinity());
  REQUIRE_THROWS_WITH(parse("model: {lr: .nano}"), Catch::Contains("model.lr"));
}

TEST_CASE("enumerations are parsed by name where the config is read, the error lists every name") {
  auto policy = [](const std::string& yaml) {
    cec::models::CecPolicyOptions o;
    cec::config::from_yaml(YAML::Load(yaml), o, "policy", "test.yaml");
    return o;
  };
  const auto o = policy("encoder: symbolic\nhead: gmm\nobservations: [{key: x, shape: [3], dtype: float32}]\n");
  REQUIRE(o.encoder() == cec::models::EncoderKind::kSymbolic);
  REQUIRE(o.head() == cec::models::HeadKind::kGmm);
  REQUIRE(o.observations().size() == 1);
  REQUIRE(o.observations()[0] == cec::core::ObsSpec{"x", {3}, cec::core::DType::kFloat32});
  REQUIRE_THROWS_WITH(policy("encoder: vit\n"), Catch::Contains("test.yaml") && Catch::Contains("policy.encoder") &&
                                                    Catch::Contains("one of: impala, symbolic, manip") &&
                                                    Catch::Contains("vit"));
  REQUIRE_THROWS_WITH(policy("head: beta\n"),
                      Catch::Contains("policy.head") && Catch::Contains("one of: categorical, gmm") && Catch::Contains("beta"));
  REQUIRE_THROWS_WITH(policy("observations: [{key: x, shape: [3], dtype: float128}]\n"),
                      Catch::Contains("policy.observations[0].dtype") &&
                          Catch::Contains("one of: bool, uint8, int8, int16, int32, int64, float16, float32, float64") &&
                          Catch::Contains("float128"));
  // Written back by name: the run folder's config.yaml reads as it was given.
  const std::string text = cec::config::dump(cec::config::to_yaml(o));
  REQUIRE_THAT(text, Catch::Contains("encoder: symbolic") && Catch::Contains("head: gmm") && Catch::Contains("dtype: float32"));
  REQUIRE((policy(text).observations() == o.observations()));
}

namespace {
struct WithOptional {
  std::optional<bool> reset;
  template <class V>
  void fields(V& v) {
    v("reset", reset);
  }
};
WithOptional parse_optional(const std::string& yaml) {
  WithOptional out;
  cec::config::from_yaml(YAML::Load(yaml), out, "", "test.yaml");
  return out;
}
}  // namespace

TEST_CASE("an optional key: left out or null is unset, a value is set, written back as it was read") {
  REQUIRE_FALSE(parse_optional("{}").reset.has_value());
  REQUIRE_FALSE(parse_optional("reset: ~\n").reset.has_value());
  REQUIRE(parse_optional("reset: false\n").reset == std::optional<bool>(false));
  REQUIRE(parse_optional("reset: true\n").reset == std::optional<bool>(true));
  REQUIRE_THROWS_WITH(parse_optional("reset: maybe\n"), Catch::Contains("test.yaml") && Catch::Contains("'reset'") &&
                                                            Catch::Contains("a boolean (true/false)") &&
                                                            Catch::Contains("maybe"));
  for (const std::optional<bool> v : {std::optional<bool>{}, std::optional<bool>{false}, std::optional<bool>{true}}) {
    WithOptional w;
    w.reset = v;
    const std::string text = cec::config::dump(cec::config::to_yaml(w));
    REQUIRE(parse_optional(text).reset == v);
  }
}

TEST_CASE("a baseline config's method sections are read and written as their methods' own types and copied deeply") {
  using cec::baselines::BaselineConfig;
  using cec::baselines::rc::AtOptions;
  using cec::baselines::rc::DtOptions;
  BaselineConfig c;
  cec::config::from_yaml(YAML::Load("{name: x, method: at, at: {batch_size: 5}, dt: {batch_size: 3}}"), c, "", "t.yaml");
  CHECK(c.options<AtOptions>().batch_size == 5);
  CHECK(c.options<DtOptions>().batch_size == 3);
  CHECK(c.options<cec::baselines::robomimic::CqlOptions>().batch == cec::baselines::robomimic::CqlOptions().batch);
  // A section's keys are checked against its own type, with the section's path.
  REQUIRE_THROWS_WITH(cec::config::from_yaml(YAML::Load("{at: {batch_sizee: 1}}"), c, "", "t.yaml"),
                      Catch::Contains("t.yaml: unknown config key 'at.batch_sizee'") &&
                          Catch::Contains("one of: model, batch_size"));
  REQUIRE_THROWS_WITH(cec::config::from_yaml(YAML::Load("{at: {batch_size: many}}"), c, "", "t.yaml"),
                      Catch::Contains("'at.batch_size'") && Catch::Contains("an integer"));
  // Written back under the methods' names, in the registry's order after the common keys, each as
  // its own type writes itself.
  const YAML::Node out = cec::config::to_yaml(c);
  std::string keys;
  for (const auto& kv : out) keys += kv.first.as<std::string>() + " ";
  CHECK(keys == "name runs_dir method data_file data train dt at bc_rnn bcq cql ");
  CHECK(cec::config::dump(out["at"]) == cec::config::dump(cec::config::to_yaml(c.options<AtOptions>())));
  CHECK(out["at"]["batch_size"].as<int>() == 5);
  // Copies own their sections.
  BaselineConfig d = c;
  d.options<AtOptions>().batch_size = 9;
  CHECK(c.options<AtOptions>().batch_size == 5);
  c = d;
  CHECK(c.options<AtOptions>().batch_size == 9);
  d.options<AtOptions>().batch_size = 1;
  CHECK(c.options<AtOptions>().batch_size == 9);
}
