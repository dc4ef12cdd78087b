// A method added from outside the library, as a researcher adds one: this folder and its one
// registration (CEC_REGISTER_METHOD at the end) are all it takes for `cec train`, `cec eval` and
// `cec export` to train, score and export it. Linked into the test-only binary `cec-toy` (the CLI's
// own sources plus this file; tests/CMakeLists.txt); tests/baselines/test_toy_method.cpp drives it.
//
// The method, `toy_linear`: behaviour cloning with one linear layer from the flattened
// observation to the logits of a discrete action; each update one SGD step on the cross-entropy of
// a batch of steps drawn uniformly from every trajectory; evaluation takes the argmax (greedy) or a
// sample of the softmax from the run's own generator.
#include <torch/torch.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "cec/baselines/method_registry.h"
#include "cec/core/error.h"
#include "cec/core/json.h"
#include "cec/export/options_json.h"
#include "cec/export/script_writer.h"
#include "models/seeded_init.h"

namespace toy {

using namespace cec;

inline constexpr const char* kToyMethod = "toy_linear";

struct ToyOptions {
  std::vector<core::ObsSpec> observations = {{"symbolic", {4, 9, 9}, core::DType::kUInt8}};
  int64_t n_actions = 7;
  int64_t batch = 16;
  double lr = 0.05;

  template <class V>
  void fields(V& v) {
    v("observations", observations);
    v("n_actions", n_actions);
    v("batch", batch);
    v("lr", lr);
  }
  int64_t in_features() const {
    int64_t n = 0;
    for (const auto& k : observations) n += k.numel();
    return n;
  }
};

void validate(const ToyOptions& o, const std::string& where) {
  if (o.observations.empty()) fail_input(where, "toy_linear.observations", "at least one key", "none");
  if (o.n_actions < 2) fail_input(where, "toy_linear.n_actions", "at least 2", std::to_string(o.n_actions));
  if (o.batch < 1) fail_input(where, "toy_linear.batch", "a positive count", std::to_string(o.batch));
  if (!(o.lr > 0)) fail_input(where, "toy_linear.lr", "a positive learning rate", std::to_string(o.lr));
}

// [N, in_features] float32: the observation keys flattened and concatenated in the options' order.
torch::Tensor features(const std::map<std::string, torch::Tensor>& obs, const ToyOptions& o, int64_t rows) {
  std::vector<torch::Tensor> parts;
  for (const auto& k : o.observations) parts.push_back(obs.at(k.key).to(torch::kFloat32).reshape({rows, -1}));
  return torch::cat(parts, 1);
}

class ToyEvalPolicy : public eval::EvalPolicy, public baselines::LogitsPolicy {
 public:
  ToyEvalPolicy(torch::nn::Linear linear, ToyOptions options, baselines::EvalSettings settings)
      : linear_(std::move(linear)), options_(std::move(options)), settings_(std::move(settings)) {}
  void begin(int64_t runs, int64_t first_run) override { rngs_ = eval::run_rngs(settings_.seed, runs, first_run); }
  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& episode_start_r) override {
    torch::NoGradGuard no_grad;
    const int64_t R = episode_start_r.size(0);
    logits_ = linear_->forward(features(obs_r, options_, R));
    if (settings_.greedy) return logits_.argmax(-1);
    std::vector<torch::Tensor> actions;
    for (int64_t r = 0; r < R; ++r)
      actions.push_back(torch::multinomial(torch::softmax(logits_[r], -1), 1, false,
                                           baselines::torch_generator(rngs_[static_cast<size_t>(r)])));
    return torch::cat(actions, 0);
  }
  std::string name() const override { return settings_.label.empty() ? kToyMethod : settings_.label; }
  const torch::Tensor& last_logits() const override { return logits_; }

 private:
  torch::nn::Linear linear_;
  ToyOptions options_;
  baselines::EvalSettings settings_;
  std::vector<core::Rng> rngs_;
  torch::Tensor logits_;
};

class ToyLinear : public baselines::Algorithm {
 public:
  ToyLinear(ToyOptions options, uint64_t seed) : options_(std::move(options)), linear_(nullptr) {
    linear_ = models::seeded_init(seed, [&] { return torch::nn::Linear(options_.in_features(), options_.n_actions); });
    optim_ = std::make_unique<torch::optim::SGD>(linear_->parameters(), torch::optim::SGDOptions(options_.lr));
  }
  std::string method() const override { return kToyMethod; }

  std::map<std::string, double> update(const std::vector<baselines::Trajectory>& data, core::Rng& rng) override {
    std::map<std::string, std::vector<torch::Tensor>> obs_parts;
    std::vector<torch::Tensor> actions;
    for (int64_t b = 0; b < options_.batch; ++b) {
      const auto& t = data[static_cast<size_t>(rng.uniform_int(0, static_cast<int64_t>(data.size()) - 1))];
      const int64_t s = rng.uniform_int(0, t.length() - 1);
      for (const auto& k : options_.observations) obs_parts[k.key].push_back(t.obs.at(k.key)[s].unsqueeze(0));
      actions.push_back(t.actions[s].unsqueeze(0));
    }
    std::map<std::string, torch::Tensor> obs;
    for (auto& [k, parts] : obs_parts) obs[k] = torch::cat(parts, 0);
    const auto loss = torch::nn::functional::cross_entropy(linear_->forward(features(obs, options_, options_.batch)),
                                                           torch::cat(actions, 0));
    const double value = loss.item<double>();
    if (!std::isfinite(value)) throw Error("toy_linear: non-finite loss " + std::to_string(value));
    optim_->zero_grad();
    loss.backward();
    optim_->step();
    return {{"loss", value}};
  }

  void save(torch::serialize::OutputArchive& archive) const override {
    archive.write("weight", linear_->weight);
    archive.write("bias", linear_->bias);
  }
  void load(torch::serialize::InputArchive& archive) override {
    torch::NoGradGuard no_grad;
    for (auto* p : {&linear_->weight, &linear_->bias}) {
      const std::string name = p == &linear_->weight ? "weight" : "bias";
      torch::Tensor t;
      archive.read(name, t);
      if (!t.sizes().equals(p->sizes())) throw Error("toy_linear checkpoint: " + name + " has another shape");
      p->copy_(t);
    }
  }

  std::unique_ptr<eval::EvalPolicy> make_eval_policy(const baselines::EvalSettings& settings) const override {
    return std::make_unique<ToyEvalPolicy>(linear_, options_, settings);
  }
  int64_t samples_per_update(const std::vector<baselines::Trajectory>&) const override { return options_.batch; }

  const ToyOptions& options() const { return options_; }
  const torch::nn::Linear& linear() const { return linear_; }

 private:
  ToyOptions options_;
  torch::nn::Linear linear_;
  std::unique_ptr<torch::optim::SGD> optim_;
};

// The TorchScript step of the greedy evaluation: the same features, the linear layer, the argmax.
baselines::BaselineScript toy_script(ToyLinear& toy) {
  namespace sc = exporting::script;
  const ToyOptions& o = toy.options();
  sc::Writer W(*toy.linear(), "linear.");
  baselines::step_input_check_method(W, o.observations);
  W.line(0, "def initial_state(self, batch: int) -> Dict[str, Tensor]:");
  W.line(1, "state: Dict[str, Tensor] = {}");
  W.line(1, "return state");
  W.blank();
  W.line(0, std::string("def distribution(self, ") + baselines::kStepArgs +
                ") -> Tuple[Dict[str, Tensor], Dict[str, Tensor]]:");
  W.line(1, "B = self._check_inputs(obs, reward, episode_start, first)");
  std::string parts;
  for (const auto& k : o.observations)
    parts += (parts.empty() ? "" : ", ") + std::string("obs[") + sc::py_str(k.key) + "].float().reshape(B, -1)";
  W.line(1, "x = torch.cat([" + parts + "], 1)");
  W.line(1, "params: Dict[str, Tensor] = {\"logits\": " + sc::linear(W, "x", "linear") + "}");
  W.line(1, "return params, state");
  W.blank();
  W.line(0, std::string("def forward(self, ") + baselines::kStepArgs + ") -> Tuple[Tensor, Dict[str, Tensor]]:");
  W.line(1, "params, new_state = self.distribution(obs, reward, episode_start, first, state)");
  W.line(1, "return torch.argmax(params[\"logits\"], -1), new_state");
  W.blank();
  baselines::BaselineScript s;
  s.method = kToyMethod;
  s.source = W.str();
  s.weights = {{"linear.", toy.linear().get()}};
  s.observations = o.observations;
  s.action = models::ActionSpec{true, o.n_actions, 0};
  s.default_preset = "maze";
  s.options_json = exporting::fields_json(o);
  s.evaluation_json = core::JsonLine().add("action", "argmax(logits)").str();
  return s;
}

}  // namespace toy

CEC_REGISTER_METHOD(cec::baselines::method_entry<toy::ToyOptions>(
    {toy::kToyMethod, false, toy::validate, [](const toy::ToyOptions& o) { return o.observations; },
     [](const toy::ToyOptions& o) { return o.n_actions; },
     [](const toy::ToyOptions& o, uint64_t seed) -> std::unique_ptr<cec::baselines::Algorithm> {
       toy::validate(o, toy::kToyMethod);
       return std::make_unique<toy::ToyLinear>(o, seed);
     },
     [](cec::baselines::Algorithm& a) { return toy::toy_script(cec::baselines::algorithm_as<toy::ToyLinear>(a)); }}));
