// PPO policy: network construction from the architecture, the policy file, acting.
#include "cec/rl/ppo_policy.h"

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/zip_check.h"

namespace cec::rl {

namespace {
constexpr const char* kFormat = "cec-ppo-policy";
// 2: the symbolic encoder normalises its planes (arch.symbolic.view); 1 fed them raw.
constexpr int64_t kVersion = 2;

torch::Tensor int_list(const std::vector<int64_t>& v) { return torch::tensor(v, torch::kInt64); }
std::vector<int64_t> to_list(const torch::Tensor& t) {
  auto c = t.to(torch::kInt64).contiguous();
  return std::vector<int64_t>(c.data_ptr<int64_t>(), c.data_ptr<int64_t>() + c.numel());
}
}  // namespace

ActorCritic build_actor_critic(const PolicyArch& arch) {
  check(arch.obs_shape.size() == 3, "PpoPolicy: the observation must be [C, H, W]");
  if (arch.field == "rgb") {
    auto o = arch.impala;
    o.in_shape(arch.obs_shape);
    return ActorCritic(torch::nn::AnyModule(models::ImpalaCnn(o)),
                       ActorCriticOptions(o.out_dim(), arch.num_actions).hidden(arch.hidden));
  }
  check(arch.field == "symbolic", "PpoPolicy: the observation field must be 'rgb' or 'symbolic', not '" +
                                      arch.field + "'");
  auto o = arch.symbolic;
  o.in_shape(arch.obs_shape);
  return ActorCritic(torch::nn::AnyModule(models::SymbolicEncoder(o)),
                     ActorCriticOptions(o.out_dim(), arch.num_actions).hidden(arch.hidden));
}

void write_arch(torch::serialize::OutputArchive& ar, const PolicyArch& a) {
  ar.write("format", c10::IValue(std::string(kFormat)));
  ar.write("version", c10::IValue(kVersion));
  ar.write("arch.field", c10::IValue(a.field));
  ar.write("arch.obs_shape", int_list(a.obs_shape));
  ar.write("arch.num_actions", c10::IValue(a.num_actions));
  ar.write("arch.hidden", c10::IValue(a.hidden));
  ar.write("arch.impala.channels", int_list(a.impala.channels()));
  ar.write("arch.impala.blocks", c10::IValue(a.impala.blocks()));
  ar.write("arch.impala.out_dim", c10::IValue(a.impala.out_dim()));
  ar.write("arch.symbolic.channels", int_list(a.symbolic.channels()));
  ar.write("arch.symbolic.out_dim", c10::IValue(a.symbolic.out_dim()));
  ar.write("arch.symbolic.view", c10::IValue(std::string(core::enum_name(a.symbolic.view()))));
  ar.write("meta.task", c10::IValue(a.task));
  ar.write("meta.difficulty", c10::IValue(a.difficulty));
  ar.write("meta.frames", c10::IValue(a.frames));
}

PolicyArch read_arch(torch::serialize::InputArchive& ar, const std::string& where) {
  auto get = [&](const char* key) {
    c10::IValue v;
    if (!ar.try_read(key, v)) fail_input(where, key, "a PPO policy entry", "nothing (not a cec PPO policy file?)");
    return v;
  };
  auto get_tensor = [&](const char* key) {
    torch::Tensor t;
    if (!ar.try_read(key, t)) fail_input(where, key, "a PPO policy entry", "nothing (not a cec PPO policy file?)");
    return t;
  };
  const auto format = get("format");
  if (!format.isString() || format.toStringRef() != kFormat)
    fail_input(where, "format", std::string("'") + kFormat + "'", format.isString() ? format.toStringRef() : "another value");
  const auto version = get("version").toInt();
  if (version == 1)
    fail_input(where, "version",
               std::to_string(kVersion) + " (symbolic planes normalised per plane, docs/ppo.md)",
               "1: a policy trained on the raw symbolic planes, which this version does not run; retrain it");
  if (version != kVersion) fail_input(where, "version", std::to_string(kVersion), std::to_string(version));
  PolicyArch a;
  a.field = get("arch.field").toStringRef();
  a.obs_shape = to_list(get_tensor("arch.obs_shape"));
  a.num_actions = get("arch.num_actions").toInt();
  a.hidden = get("arch.hidden").toInt();
  a.impala.channels(to_list(get_tensor("arch.impala.channels")));
  a.impala.blocks(get("arch.impala.blocks").toInt());
  a.impala.out_dim(get("arch.impala.out_dim").toInt());
  a.symbolic.channels(to_list(get_tensor("arch.symbolic.channels")));
  a.symbolic.out_dim(get("arch.symbolic.out_dim").toInt());
  const std::string view = get("arch.symbolic.view").toStringRef();
  const auto plane_view = core::enum_from_name<models::PlaneView>(view);
  if (!plane_view) fail_input(where, "arch.symbolic.view", "one of: " + core::enum_choices<models::PlaneView>(), "'" + view + "'");
  a.symbolic.view(*plane_view);
  a.task = get("meta.task").toStringRef();
  a.difficulty = get("meta.difficulty").toDouble();
  a.frames = get("meta.frames").toInt();
  return a;
}

PpoPolicy::PpoPolicy(PolicyArch arch, ActorCritic net) : arch_(std::move(arch)), net_(std::move(net)) {}

PpoPolicy PpoPolicy::load(const std::string& path, torch::Device device) {
  if (!core::file_exists(path)) fail_input(path, "policy file", "an existing file", "no such file");
  torch::serialize::InputArchive ar = core::load_verified_archive(path, "a cec PPO policy (torch archive)", device);
  PolicyArch arch = read_arch(ar, path);
  ActorCritic net = build_actor_critic(arch);
  torch::serialize::InputArchive model;
  if (!ar.try_read("model", model)) fail_input(path, "model", "the network weights", "nothing");
  try {
    net->load(model);
  } catch (const c10::Error& e) {
    fail_input(path, "model", "weights matching the stored architecture", "mismatching weights");
  }
  net->to(device);
  net->eval();
  return PpoPolicy(std::move(arch), std::move(net));
}

void PpoPolicy::save(const std::string& path) const {
  torch::serialize::OutputArchive ar;
  write_arch(ar, arch_);
  torch::serialize::OutputArchive model;
  net_->save(model);
  ar.write("model", model);
  core::atomic_write_archive(path, ar);
}

torch::Tensor sample_actions(const torch::Tensor& logits_na, core::Rng& rng) {
  const auto p = torch::softmax(logits_na.to(torch::kCPU, torch::kFloat64), 1).contiguous();
  const int64_t N = p.size(0), A = p.size(1);
  auto out = torch::empty({N}, torch::kInt64);
  const double* pp = p.data_ptr<double>();
  int64_t* op = out.data_ptr<int64_t>();
  for (int64_t n = 0; n < N; ++n) {
    const double u = rng.uniform();
    double c = 0;
    int64_t a = A - 1;
    for (int64_t j = 0; j < A; ++j) {
      c += pp[n * A + j];
      if (u < c) {
        a = j;
        break;
      }
    }
    op[n] = a;
  }
  return out;
}

PolicyAct PpoPolicy::act(const torch::Tensor& obs_n, const torch::Tensor& h_nh, const torch::Tensor& first_n,
                         bool greedy, core::Rng* rng) const {
  const auto& shape = arch_.obs_shape;
  if (obs_n.dim() != 4 || obs_n.size(1) != shape[0] || obs_n.size(2) != shape[1] || obs_n.size(3) != shape[2])
    fail_input("PpoPolicy::act", "obs", "[N, " + std::to_string(shape[0]) + ", " + std::to_string(shape[1]) + ", " +
                   std::to_string(shape[2]) + "] (" + arch_.field + ")",
               "a tensor of shape " + c10::str(obs_n.sizes()));
  if (h_nh.dim() != 2 || h_nh.size(0) != obs_n.size(0) || h_nh.size(1) != arch_.hidden)
    fail_input("PpoPolicy::act", "state", "[N, " + std::to_string(arch_.hidden) + "]", c10::str(h_nh.sizes()));
  check(greedy || rng != nullptr, "PpoPolicy::act: sampling needs an Rng");
  torch::NoGradGuard no_grad;
  auto s = const_cast<ActorCritic&>(net_)->step(obs_n, h_nh, first_n.to(torch::kBool));
  PolicyAct out;
  out.actions_n = greedy ? s.logits_na.argmax(1) : sample_actions(s.logits_na, *rng);
  out.h_nh = s.h_nh;
  out.logits_na = s.logits_na;
  out.value_n = s.value_n;
  return out;
}

}  // namespace cec::rl
