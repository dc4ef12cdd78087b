// DAgger's labelled recording (`cec eval --record`, run_evaluation's record_store): every episode
// the policy plays, in (run, episode) order, each state labelled by the exploring demonstrator.
// Checked against a second code path: each run replayed on an env of its own (the evaluator's seed
// rule by hand) with the policy's actions recomputed and a fresh demonstrator asked at every state.
#include <catch2/catch.hpp>

#include <filesystem>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/rng.h"
#include "cec/eval/eval_run.h"
#include "cec/eval/evaluator.h"
#include "cec/io/episode_reader.h"
#include "envs/maze/explorer.h"

using namespace cec;
namespace fs = std::filesystem;

namespace {

// The policy's action at the t-th step (counted over the whole run) of run r: fixed, so the test
// can recompute it; off the demonstrator's path most of the time.
int64_t scripted_action(int64_t run, int64_t t) { return static_cast<int64_t>(core::mix_seed(run, t) % 7); }

class ScriptedPolicy : public eval::EvalPolicy {
 public:
  void begin(int64_t runs, int64_t first_run) override {
    first_ = first_run;
    t_.assign(static_cast<size_t>(runs), 0);
  }
  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor&) override {
    const int64_t n = obs_r.begin()->second.size(0);
    auto out = torch::zeros({n}, torch::kInt64);
    for (int64_t i = 0; i < n; ++i) out[i] = scripted_action(first_ + i, t_[static_cast<size_t>(i)]++);
    return out;
  }
  std::string name() const override { return "scripted"; }

 private:
  int64_t first_ = 0;
  std::vector<int64_t> t_;
};

eval::EvalConfig maze_config(const std::string& dir) {
  eval::EvalConfig c;
  c.name = "rec";
  c.runs_dir = dir;
  c.tensorboard = false;
  c.env.task = "goal_maze";
  c.env.difficulty = 2;
  c.env.observation = envs::maze::ObservationMode::kSymbolic;
  c.env.symbolic_view = envs::maze::SymbolicView::kOccluded;
  c.env.horizon = 25;
  c.env.world_episodes = 0;  // every episode of a run on one maze, as the positive control
  c.eval.runs = 5;
  c.eval.batch = 2;  // three batches: the store must still be in (run, episode) order
  c.eval.seed = 77;
  c.eval.sequencing.mode = eval::SequencingMode::kNone;
  c.eval.sequencing.test_difficulty = 2;
  c.eval.sequencing.test_episodes = 3;
  return c;
}

}  // namespace

TEST_CASE("a labelled recording holds the policy's own states with the demonstrator's actions, checked by replay") {
  const fs::path dir = fs::temp_directory_path() / ("cec_labelled_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto config = maze_config(dir.string());
  const std::string store = (dir / "store").string();
  ScriptedPolicy policy, plain_policy;
  const auto recorded = eval::run_evaluation(config, policy, "scripted", (dir / "with").string(), store);
  const auto plain = eval::run_evaluation(config, plain_policy, "scripted", (dir / "without").string());
  // Recording changes no action: the evaluation is the one without it, episode for episode.
  CHECK(core::read_text((dir / "with/episodes.csv").string()) == core::read_text((dir / "without/episodes.csv").string()));
  CHECK(recorded.plain.mean == plain.plain.mean);

  const int64_t runs = config.eval.runs, K = config.eval.sequencing.test_episodes;
  io::EpisodeReader reader(store);
  REQUIRE(reader.size() == runs * K);
  int64_t i = 0, frames = 0, disagreements = 0;
  for (int64_t r = 0; r < runs; ++r) {
    auto env = envs::maze::make_env(config.env, "test");
    const auto* maze = envs::maze::find_maze_env(*env);
    REQUIRE(maze != nullptr);
    envs::maze::Explorer demonstrator;  // a fresh one per run, its memory kept over the run
    int64_t t_run = 0;
    for (int64_t k = 0; k < K; ++k, ++i) {
      INFO("run " << r << " episode " << k);
      const auto& info = reader.info(i);
      CHECK(std::get<int64_t>(info.extra.at("world")) == r);
      CHECK(std::get<int64_t>(info.extra.at("world_episode")) == k);
      CHECK(info.stage_update == i);
      envs::EpisodeConfig c;
      c.seed = core::mix_seed(core::mix_seed(config.eval.seed, static_cast<uint64_t>(r)), static_cast<uint64_t>(k));
      c.difficulty = 2;
      CHECK(info.seed == static_cast<int64_t>(c.seed));
      const auto ep = reader.read(i);
      const envs::Observation* obs = &env->reset(c);
      int64_t T = 0, agree = 0;
      bool success = false;
      double ret = 0;
      for (;; ++T, ++t_run) {
        REQUIRE(T < ep.actions.size(0));
        const auto& field = env->spec().observations.at(0);
        const auto seen = torch::from_blob(const_cast<uint8_t*>(obs->data(0)), field.shape, torch::kUInt8);
        CHECK(torch::equal(ep.obs.at(field.key)[T], seen));
        const int64_t label = demonstrator.act(*maze);
        CHECK(ep.actions[T].item<int64_t>() == label);
        const int64_t a = scripted_action(r, t_run);
        agree += a == label;
        const auto step = env->step(a);
        CHECK(ep.rewards[T].item<float>() == static_cast<float>(step.info.raw_reward));
        ret += step.info.raw_reward;
        obs = step.obs;
        if (step.done) {
          success = step.success;
          ++T, ++t_run;
          break;
        }
      }
      CHECK(ep.actions.size(0) == T);
      CHECK(info.success == success);
      CHECK(info.episode_return == ret);
      CHECK(std::get<double>(info.extra.at("agreement")) == Approx(double(agree) / double(T)));
      disagreements += T - agree;
      frames += T;
      CHECK(info.stage_frames == frames);
    }
  }
  CHECK(disagreements > 0);  // the policy's states are off the demonstrator's path: labels differ

  // The store is written whole: a second recording into it is refused, naming it.
  ScriptedPolicy again;
  CHECK_THROWS_WITH(eval::run_evaluation(config, again, "scripted", (dir / "again").string(), store),
                    Catch::Contains(store) && Catch::Contains("new or empty") && Catch::Contains("15 episodes"));
  // Labels are the maze demonstrator's: Lift and Can are refused before anything runs.
  auto manip = config;
  manip.suite = eval::Suite::kManip;
  manip.eval.sequencing.mode = eval::SequencingMode::kNone;
  CHECK_THROWS_WITH(eval::run_evaluation(manip, again, "scripted", (dir / "manip").string(), (dir / "m").string()),
                    Catch::Contains("suite") && Catch::Contains("exploring demonstrator"));
  fs::remove_all(dir);
}

TEST_CASE("the evaluator's recording: every state labelled before its step, episodes in (run, episode) order") {
  // One-step episodes of a constant env: the labeller's calls and the sink's order are exact.
  class OneStep : public envs::Env {
   public:
    OneStep() {
      spec_.task = "one_step";
      spec_.observations = {{"x", {1}, core::DType::kFloat32}};
      spec_.action = envs::ActionSpec::discrete({"a", "b", "c"});
      spec_.horizon = 1;
      obs_ = envs::make_observation(spec_);
    }
    const envs::Spec& spec() const override { return spec_; }
    const envs::Observation& reset(const envs::EpisodeConfig& c) override {
      *reinterpret_cast<float*>(obs_.data(0)) = static_cast<float>(c.seed % 89);
      return obs_;
    }
    envs::StepResult step(const envs::Action& a) override {
      envs::StepResult r;
      r.obs = &obs_;
      r.success = a.index == 2;
      r.reward = r.info.raw_reward = r.success ? 1.0f : 0.0f;
      r.done = true;
      return r;
    }
    const envs::Observation& observation() const override { return obs_; }

   private:
    envs::Spec spec_;
    envs::Observation obs_;
  };
  class ObsPolicy : public eval::EvalPolicy {
   public:
    void begin(int64_t, int64_t) override {}
    torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor&) override {
      return (obs_r.at("x").select(1, 0).to(torch::kInt64)) % 3;
    }
    std::string name() const override { return "obs"; }
  } policy;
  eval::EvaluatorOptions o;
  o.runs = 5;
  o.batch = 2;
  o.seed = 3;
  o.sequencing.test_episodes = 4;
  std::vector<eval::LabelledEpisode> got;
  int calls = 0;
  eval::Recording rec;
  rec.labeller = [&](int run, envs::Env&) {
    ++calls;
    return static_cast<int64_t>(run % 3);
  };
  rec.sink = [&](eval::LabelledEpisode&& e) { got.push_back(std::move(e)); };
  const auto result = eval::evaluate([](int) { return std::make_unique<OneStep>(); }, policy, o, 0.0, {}, {}, rec);
  CHECK(calls == 20);
  REQUIRE(got.size() == 20);
  for (size_t j = 0; j < got.size(); ++j) {
    const auto& e = got[j];
    const int run = static_cast<int>(j / 4);
    const int64_t k = static_cast<int64_t>(j % 4);
    INFO("episode " << j);
    CHECK(e.run == run);
    CHECK(e.episode == k);
    const uint64_t seed = core::mix_seed(core::mix_seed(3, static_cast<uint64_t>(run)), static_cast<uint64_t>(k));
    CHECK(e.seed == seed);
    REQUIRE(e.labels.size() == 1);
    CHECK(e.labels[0] == run % 3);
    const int64_t x = static_cast<int64_t>(seed % 89);
    CHECK(e.obs.at("x")[0].item<float>() == static_cast<float>(x));
    CHECK(e.executed[0] == x % 3);
    CHECK(e.success == (x % 3 == 2));
    CHECK(e.rewards[0] == (e.success ? 1.0f : 0.0f));
    CHECK(e.success == result.episodes[j].success);
  }
}
