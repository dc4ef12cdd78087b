// The method registry: every method `cec train` trains on a curriculum's episodes through the
// Algorithm interface (algorithm.h) and the one baseline training loop (baseline_trainer.h): DT,
// AT, BC-RNN, BCQ, CQL, and any method registered from outside the library. An entry owns its
// options section (its own type, read and written under the method's name), the checks of it, the
// observation and action specs the data must match, the factory of its Algorithm (training step,
// checkpoint contents, evaluation policy) and its TorchScript export. `cec train`, `cec eval`,
// `cec export`, the config reader, the fuzz target and the config tests look methods up here;
// nothing outside a method's folder names it.
//
// Adding a method: a folder with its options struct (a fields() visitor), its Algorithm and its
// export, and one registration:
//
//   CEC_REGISTER_METHOD(cec::baselines::method_entry<MyOptions>({"my_method", false, validate_fn,
//                       observations_fn, n_actions_fn, make_fn, script_fn}));
//
// in a source file linked into the executable (the paper's five are listed in method_registry.cpp,
// the one file that names them all; tests/toy_method/ registers a method from outside).
#pragma once
#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cec/baselines/algorithm.h"
#include "cec/baselines/baseline_script.h"
#include "cec/core/error.h"
#include "cec/core/yaml_bind.h"
#include "models/obs_spec.h"

namespace cec::baselines {

// One method's options section of a baseline config, of the method's own options type.
class MethodSection {
 public:
  virtual ~MethodSection() = default;
  virtual std::unique_ptr<MethodSection> clone() const = 0;
  // The config reader's and writer's hooks (cec/core/yaml_bind.h: has_yaml_io).
  virtual void read_yaml(const YAML::Node& node, const std::string& path, const std::string& source) = 0;
  virtual YAML::Node to_yaml_node() const = 0;
};

template <class O>
class OptionsSection final : public MethodSection {
 public:
  O value;
  std::unique_ptr<MethodSection> clone() const override { return std::make_unique<OptionsSection>(*this); }
  void read_yaml(const YAML::Node& node, const std::string& path, const std::string& source) override {
    config::from_yaml(node, value, path, source);
  }
  YAML::Node to_yaml_node() const override { return config::to_yaml(value); }
};

// A method as the registry holds it (method_entry() writes one from typed functions).
struct MethodEntry {
  std::string name;
  bool transitions = false;  // trained on (s, a, r, s'): RoboMimic next_obs is loaded
  std::function<std::unique_ptr<MethodSection>()> default_section;
  std::function<void(const MethodSection&, const std::string& where)> validate;
  std::function<std::vector<core::ObsSpec>(const MethodSection&)> observations;
  std::function<int64_t(const MethodSection&)> n_actions;  // > 0: discrete actions; 0: continuous
  // The method's networks, initialised from the seed (train.seed).
  std::function<std::unique_ptr<Algorithm>(const MethodSection&, uint64_t seed)> make;
  // The trained method's TorchScript export (its algorithm is the one `make` builds).
  std::function<BaselineScript(Algorithm&)> script;
};

// A method written against its own options type O.
template <class O>
struct MethodDefinition {
  std::string name;
  bool transitions = false;
  std::function<void(const O&, const std::string&)> validate;
  std::function<std::vector<core::ObsSpec>(const O&)> observations;
  std::function<int64_t(const O&)> n_actions;
  std::function<std::unique_ptr<Algorithm>(const O&, uint64_t)> make;
  std::function<BaselineScript(Algorithm&)> script;
};

// The options of a section the registry made for O (an Error for another method's section).
template <class O>
const O& section_options(const MethodSection& section) {
  const auto* s = dynamic_cast<const OptionsSection<O>*>(&section);
  if (!s) throw Error("method registry: a section read as another method's options type");
  return s->value;
}

template <class O>
MethodEntry method_entry(MethodDefinition<O> d) {
  MethodEntry e;
  e.name = d.name;
  e.transitions = d.transitions;
  e.default_section = [] { return std::make_unique<OptionsSection<O>>(); };
  e.validate = [f = d.validate](const MethodSection& s, const std::string& where) { f(section_options<O>(s), where); };
  e.observations = [f = d.observations](const MethodSection& s) { return f(section_options<O>(s)); };
  e.n_actions = [f = d.n_actions](const MethodSection& s) { return f(section_options<O>(s)); };
  e.make = [f = d.make](const MethodSection& s, uint64_t seed) { return f(section_options<O>(s), seed); };
  e.script = d.script;
  return e;
}

// The algorithm an entry's `make` built, as its own type (for the entry's `script`).
template <class T>
T& algorithm_as(Algorithm& algorithm) {
  return dynamic_cast<T&>(algorithm);
}

// Every registered method: the paper's five in the order of its tables, then the ones registered
// with CEC_REGISTER_METHOD, in registration order.
const std::vector<MethodEntry>& registered_methods();
const MethodEntry* find_method(const std::string& name);
// Adds an entry; a cec::Error when the name is empty, CEC's own or taken, or a function is missing.
void register_method(MethodEntry entry);

struct MethodRegistrar {
  explicit MethodRegistrar(MethodEntry entry) { register_method(std::move(entry)); }
};

// Every registered method's section, in the registry's order, each of its method's options type
// (defaults until a config is read). Copies are deep.
class MethodSections {
 public:
  MethodSections();
  MethodSections(const MethodSections& other);
  MethodSections& operator=(const MethodSections& other);
  MethodSections(MethodSections&&) noexcept = default;
  MethodSections& operator=(MethodSections&&) noexcept = default;

  // The section of method `name` (a cec::Error when no method has that name).
  const MethodSection& at(const std::string& name) const;
  // The one section of options type O.
  template <class O>
  O& get() {
    for (auto& [name, section] : sections_)
      if (auto* s = dynamic_cast<OptionsSection<O>*>(section.get())) return s->value;
    throw Error("method registry: no registered method has this options type");
  }
  template <class O>
  const O& get() const {
    return const_cast<MethodSections*>(this)->get<O>();
  }
  // v(name, section) for each, as a fields() visitor calls it.
  template <class V>
  void visit(V& v) {
    for (auto& [name, section] : sections_) v(name.c_str(), *section);
  }

 private:
  std::vector<std::pair<std::string, std::unique_ptr<MethodSection>>> sections_;
};

}  // namespace cec::baselines

#define CEC_METHOD_CONCAT2(a, b) a##b
#define CEC_METHOD_CONCAT(a, b) CEC_METHOD_CONCAT2(a, b)
// CEC_REGISTER_METHOD(cec::baselines::method_entry<Options>({...})); at namespace scope.
#define CEC_REGISTER_METHOD(entry) \
  static ::cec::baselines::MethodRegistrar CEC_METHOD_CONCAT(cec_method_registrar_, __COUNTER__)(entry)
