// Config binding: nested options, overrides, unknown keys and wrong types named in the error.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "cec/config/yaml_bind.h"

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
