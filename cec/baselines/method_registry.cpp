// The method registry and the paper's five baselines' entries.
#include "cec/baselines/method_registry.h"

#include "cec/baselines/rc/at.h"
#include "cec/baselines/rc/dt.h"
#include "cec/baselines/rc/rc_script.h"
#include "cec/baselines/robomimic/bc_rnn.h"
#include "cec/baselines/robomimic/bcq.h"
#include "cec/baselines/robomimic/cql.h"
#include "cec/baselines/robomimic/robomimic_script.h"
#include "cec/train/train_config.h"

namespace cec::baselines {

namespace {

// The paper's baselines, in the order of its tables.
std::vector<MethodEntry> builtin_methods() {
  namespace rm = robomimic;
  std::vector<MethodEntry> m;
  m.push_back(method_entry<rc::DtOptions>(
      {rc::kDtMethod, false, [](const rc::DtOptions& o, const std::string& w) { rc::validate(o, w); },
       [](const rc::DtOptions& o) { return o.model.observations; }, [](const rc::DtOptions& o) { return o.model.n_actions; },
       [](const rc::DtOptions& o, uint64_t seed) { return rc::make_dt(o, seed); },
       [](Algorithm& a) { return rc::dt_script(algorithm_as<rc::Dt>(a)); }}));
  m.push_back(method_entry<rc::AtOptions>(
      {rc::kAtMethod, false, [](const rc::AtOptions& o, const std::string& w) { rc::validate(o, w); },
       [](const rc::AtOptions& o) { return o.model.observations; }, [](const rc::AtOptions& o) { return o.model.n_actions; },
       [](const rc::AtOptions& o, uint64_t seed) { return rc::make_at(o, seed); },
       [](Algorithm& a) { return rc::at_script(algorithm_as<rc::At>(a)); }}));
  m.push_back(method_entry<rm::BcRnnOptions>(
      {rm::kBcRnnMethod, false, [](const rm::BcRnnOptions& o, const std::string& w) { rm::validate(o, w); },
       [](const rm::BcRnnOptions& o) { return o.observations; }, [](const rm::BcRnnOptions&) { return int64_t{0}; },
       [](const rm::BcRnnOptions& o, uint64_t seed) { return rm::make_bc_rnn(o, seed); },
       [](Algorithm& a) { return rm::bc_rnn_script(algorithm_as<rm::BcRnn>(a)); }}));
  m.push_back(method_entry<rm::BcqOptions>(
      {rm::kBcqMethod, true, [](const rm::BcqOptions& o, const std::string& w) { rm::validate(o, w); },
       [](const rm::BcqOptions& o) { return o.observations; }, [](const rm::BcqOptions&) { return int64_t{0}; },
       [](const rm::BcqOptions& o, uint64_t seed) { return rm::make_bcq(o, seed); },
       [](Algorithm& a) { return rm::bcq_script(algorithm_as<rm::Bcq>(a)); }}));
  m.push_back(method_entry<rm::CqlOptions>(
      {rm::kCqlMethod, true, [](const rm::CqlOptions& o, const std::string& w) { rm::validate(o, w); },
       [](const rm::CqlOptions& o) { return o.observations; }, [](const rm::CqlOptions&) { return int64_t{0}; },
       [](const rm::CqlOptions& o, uint64_t seed) { return rm::make_cql(o, seed); },
       [](Algorithm& a) { return rm::cql_script(algorithm_as<rm::Cql>(a)); }}));
  return m;
}

// Built on first use (registrations at static initialisation may come before or after any other
// use), so the built-ins always come first.
std::vector<MethodEntry>& registry() {
  static std::vector<MethodEntry> methods = builtin_methods();
  return methods;
}

}  // namespace

const std::vector<MethodEntry>& registered_methods() { return registry(); }

const MethodEntry* find_method(const std::string& name) {
  for (const auto& m : registry())
    if (m.name == name) return &m;
  return nullptr;
}

void register_method(MethodEntry entry) {
  const std::string what = "method registry: registering '" + entry.name + "': ";
  if (entry.name.empty()) throw Error(what + "a method needs a name");
  if (entry.name == train::kCecMethod) throw Error(what + "the name is CEC's own method");
  if (find_method(entry.name)) throw Error(what + "a method of that name is registered already");
  if (!entry.default_section || !entry.validate || !entry.observations || !entry.n_actions || !entry.make ||
      !entry.script)
    throw Error(what + "every function of the entry is needed (default_section, validate, observations, n_actions, "
                       "make, script)");
  registry().push_back(std::move(entry));
}

MethodSections::MethodSections() {
  for (const auto& m : registry()) sections_.emplace_back(m.name, m.default_section());
}

MethodSections::MethodSections(const MethodSections& other) {
  for (const auto& [name, section] : other.sections_) sections_.emplace_back(name, section->clone());
}

MethodSections& MethodSections::operator=(const MethodSections& other) {
  if (this != &other) *this = MethodSections(other);
  return *this;
}

const MethodSection& MethodSections::at(const std::string& name) const {
  for (const auto& [n, section] : sections_)
    if (n == name) return *section;
  throw Error("method registry: no method named '" + name + "'");
}

}  // namespace cec::baselines
