// One evaluation with its outputs.
#include "cec/eval/eval_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/json.h"
#include "cec/core/tensorboard.h"
#include "cec/dist/group.h"
#include "cec/eval/summary.h"
#include "cec/io/episode_writer.h"
#include "envs/maze/explorer.h"
#include "envs/video.h"

namespace cec::eval {

namespace {
// The training step of a checkpoint file step_<N>.pt (the trainers' naming); 0 for other sources.
int64_t checkpoint_step(const std::string& source) {
  const std::string name = std::filesystem::path(source).filename().string();
  if (name.size() <= 8 || name.rfind("step_", 0) != 0 || name.substr(name.size() - 3) != ".pt") return 0;
  const std::string digits = name.substr(5, name.size() - 8);
  if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 18) return 0;
  return std::stoll(digits);
}

void write_tensorboard(const EvalResult& result, const std::string& source, const std::string& out_dir) {
  const int64_t step = checkpoint_step(source);
  std::vector<std::pair<std::string, double>> v = {{"eval/success", result.score.mean},
                                                   {"eval/plain_success", result.plain.mean}};
  std::map<int, std::pair<double, double>> levels;  // level -> (successes, episodes)
  for (const auto& e : result.episodes) {
    levels[e.level].first += e.success ? 1 : 0;
    levels[e.level].second += 1;
  }
  for (const auto& [level, n] : levels)
    v.emplace_back("eval/success_level_" + std::to_string(level), n.first / n.second);
  core::TensorboardWriter tb(out_dir);
  // A new evaluation into the folder replaces summary.json; TensorBoard drops the earlier files'
  // scalars at this step (and later ones) the same way.
  tb.restart(step);
  tb.scalars(step, v);
}
}  // namespace

void validate(const EvalConfig& c, const std::string& where) {
  if (c.checkpoints == CheckpointChoice::kAll && c.policy != PolicyKind::kTrained)
    fail_input(where, "checkpoints",
               std::string("'newest' for policy ") + core::enum_name(c.policy) + " (only CEC runs have checkpoints)",
               "'all'");
  if (c.video_size < 16 || c.video_size > 2048)
    fail_input(where, "video_size", "16..2048 pixels", std::to_string(c.video_size));
  if (c.video_episodes < 1) fail_input(where, "video_episodes", ">= 1", std::to_string(c.video_episodes));
  if (!(c.video_fps > 0)) fail_input(where, "video_fps", "> 0", std::to_string(c.video_fps));
  if (c.suite == Suite::kManip && c.eval.sequencing.mode != SequencingMode::kNone)
    fail_input(where, "eval.sequencing.mode", "none (Lift and Can have no difficulty levels)",
               std::string("'") + core::enum_name(c.eval.sequencing.mode) + "'");
  c.eval.validate(where);
  if (c.eval.prompt_episodes > 0 && (c.suite != Suite::kMaze || c.prompt_teacher != "explorer"))
    fail_input(where, "prompt_teacher",
               "explorer with eval.prompt_episodes > 0 (the maze suite's exploring demonstrator)",
               "'" + c.prompt_teacher + "' (suite " + core::enum_name(c.suite) + ")");
  if (c.eval.prompt_episodes == 0 && !c.prompt_teacher.empty())
    fail_input(where, "prompt_teacher", "empty without eval.prompt_episodes", "'" + c.prompt_teacher + "'");
}

std::unique_ptr<envs::Env> make_eval_env(const EvalConfig& config, const std::string& where) {
  if (config.suite == Suite::kManip)
    return std::make_unique<envs::manip::ManipTaskEnv>(config.manip.env_options(where));
  return envs::maze::make_env(config.env, where);
}

size_t best_checkpoint(const std::vector<MethodResult>& results) {
  check(!results.empty(), "best_checkpoint: no results");
  size_t best = 0;
  for (size_t i = 1; i < results.size(); ++i)
    if (results[i].plain.mean > results[best].plain.mean) best = i;
  return best;
}

MethodResult run_evaluation(const EvalConfig& config, EvalPolicy& policy, const std::string& source,
                            const std::string& out_dir, const std::string& record_store) {
  const std::string where = "eval config '" + config.name + "'";
  validate(config, where);
  // Builds one env first so that a bad task or difficulty fails before any run starts.
  auto probe = make_eval_env(config, where);
  double test_difficulty = config.eval.sequencing.test_difficulty;
  if (test_difficulty < 0) {
    const auto* maze = envs::maze::find_maze_env(*probe);
    test_difficulty = config.suite == Suite::kManip ? 0.0 : (maze ? maze->difficulty() : config.env.difficulty);
  }
  probe.reset();
  auto make = [&](int) { return make_eval_env(config, where); };

  core::ensure_dir(out_dir);
  std::unique_ptr<envs::VideoWriter> video;
  EnvObserver observer;
  if (!config.video.empty()) {
    // The frame size is fixed by the first picture (maze maps differ in width per task size).
    observer = [&](int run, int64_t episode, envs::Env& env) {
      if (run != 0 || episode >= config.video_episodes) return;
      const envs::Frame f = envs::render_frame(env, config.video_size);
      if (!video) {
        const int w = (f.width + 1) / 2 * 2, h = (f.height + 1) / 2 * 2;  // even sides for mp4v
        video = std::make_unique<envs::VideoWriter>(config.video, w, h, config.video_fps);
      }
      video->write(f);
    };
  }
  // A distributed job (`cec launch`): each rank plays its block of the runs and every rank gets the
  // merged records, so the result is the one a single process computes; rank 0 writes the files.
  const std::shared_ptr<dist::Group> group = dist::world();
  EvaluatorOptions options = config.eval;
  if (group) {
    const auto [begin, end] = dist::shard_range(options.runs, group->rank(), group->world_size());
    options.run_begin = static_cast<int>(begin);
    options.run_end = static_cast<int>(end);
  }
  // The demonstration prompt's teacher: one exploring demonstrator per run.
  std::vector<envs::maze::Explorer> teachers;
  Teacher teacher;
  if (options.prompt_episodes > 0) {
    teachers.resize(static_cast<size_t>(options.runs));
    teacher = [&teachers](int run, envs::Env& env) {
      const auto* maze = envs::maze::find_maze_env(env);
      check(maze != nullptr, "prompt teacher: not a maze env");
      return teachers.at(static_cast<size_t>(run)).act(*maze);
    };
  }
  // DAgger's recording: the demonstrator labels every state the policy visits.
  std::vector<envs::maze::Explorer> labellers;
  Recording recording;
  std::unique_ptr<io::EpisodeWriter> writer;
  int64_t frames = 0;
  if (!record_store.empty()) {
    if (config.suite != Suite::kMaze)
      fail_input(where, "suite", "maze for a labelled recording (the labeller is the maze's exploring demonstrator)",
                 std::string("'") + core::enum_name(config.suite) + "'");
    if (group) fail_input(where, "recording", "a single-process evaluation", "a distributed job");
    writer = std::make_unique<io::EpisodeWriter>(record_store);
    if (writer->size() > 0)
      fail_input(record_store, "episodes", "a new or empty episode store (a labelled recording writes it whole)",
                 std::to_string(writer->size()) + " episodes");
    labellers.resize(static_cast<size_t>(options.runs));
    recording.labeller = [&labellers](int run, envs::Env& env) {
      const auto* maze = envs::maze::find_maze_env(env);
      check(maze != nullptr, "labelled recording: not a maze env");
      return labellers.at(static_cast<size_t>(run)).act(*maze);
    };
    recording.sink = [&](LabelledEpisode&& e) {
      io::Episode ep;
      const int64_t T = static_cast<int64_t>(e.labels.size());
      int64_t agree = 0;
      for (int64_t t = 0; t < T; ++t) agree += e.labels[t] == e.executed[t] ? 1 : 0;
      frames += T;
      ep.info.task = config.env.task;
      ep.info.difficulty = e.difficulty;
      ep.info.stage_update = writer->size();
      ep.info.stage_frames = frames;
      ep.info.episode_return = e.ret;
      ep.info.success = e.success;
      ep.info.seed = static_cast<int64_t>(e.seed);
      ep.info.extra["world"] = static_cast<int64_t>(e.run);
      ep.info.extra["world_episode"] = e.episode;
      ep.info.extra["agreement"] = T > 0 ? double(agree) / double(T) : 0.0;
      for (auto& [key, steps] : e.obs) ep.obs[key] = torch::stack(steps);
      ep.actions = torch::tensor(e.labels, torch::kInt64);
      ep.rewards = torch::from_blob(e.rewards.data(), {T}, torch::kFloat32).clone();
      ep.dones = torch::zeros({T}, torch::kBool);
      ep.dones[T - 1] = true;
      writer->append(ep);
    };
  }
  EvalResult result = evaluate(make, policy, options, test_difficulty, observer, teacher, recording);
  if (writer) writer->close();
  if (video) video->close();
  if (group) {
    const auto parts = group->all_gather_bytes(serialise_episodes(result) + "#" + std::to_string(result.steps) + " " +
                                                   std::to_string(result.seconds),
                                               "gathering the runs of evaluation " + out_dir);
    std::vector<EpisodeRecord> all;
    int64_t steps = 0;
    double seconds = 0;
    for (size_t r = 0; r < parts.size(); ++r) {
      const std::string where = group->name() + ": the runs of rank " + std::to_string(r);
      const size_t hash = parts[r].rfind('#');
      if (hash == std::string::npos) fail_input(where, "trailer", "'#steps seconds'", "nothing");
      const auto records = parse_episodes(parts[r].substr(0, hash), where);
      all.insert(all.end(), records.begin(), records.end());
      long long s = 0;
      double t = 0;
      if (std::sscanf(parts[r].c_str() + hash + 1, "%lld %lg", &s, &t) != 2)
        fail_input(where, "trailer", "'#steps seconds'", "'" + parts[r].substr(hash) + "'");
      steps += s;
      seconds = std::max(seconds, t);
    }
    result = score_runs(std::move(all), options.runs);
    result.steps = steps;
    result.seconds = seconds;
  }
  const bool lead = !group || group->is_lead();

  if (lead) write_episode_csv(result, out_dir + "/episodes.csv");
  // robomimic's protocol scores every policy on Lift and Can by plain success.
  const bool window = config.suite != Suite::kManip && policy.scored_by_window();
  MethodResult row{config.label.empty() ? source : config.label, result.score, config.eval.runs, source, result.plain,
                   window};
  const std::string task = config.suite == Suite::kManip ? config.manip.task : config.env.task;
  std::string scores = "[", plain = "[";
  for (size_t i = 0; i < result.run_scores.size(); ++i) {
    scores += (i ? ", " : "") + core::json_number(result.run_scores[i]);
    plain += (i ? ", " : "") + core::json_number(result.run_plain[i]);
  }
  scores += "]", plain += "]";
  core::JsonLine summary;
  summary.add("method", row.method)
      .add("source", source)
      .add("suite", core::enum_name(config.suite))
      .add("task", task)
      .add("setting", config.setting.empty() ? task_display_name(task) : config.setting)
      .add("test_difficulty", test_difficulty)
      .add("sequencing", core::enum_name(config.eval.sequencing.mode))
      .add("runs", config.eval.runs)
      .add("test_episodes", config.eval.sequencing.test_episodes)
      .add("success_mean", result.score.mean)
      .add("success_std", result.score.std)
      .add_raw("run_scores", scores)
      .add("plain_success_mean", result.plain.mean)
      .add("plain_success_std", result.plain.std)
      .add_raw("run_plain", plain)
      .add("paper_rule", row.scored_by_window ? "window" : "plain")
      .add("paper_score_mean", row.paper_score().mean)
      .add("paper_score_std", row.paper_score().std)
      .add("policy_steps", result.steps)
      .add("seconds", result.seconds)
      .add("steps_per_s", result.seconds > 0 ? result.steps / result.seconds : 0.0);
  if (config.training_seed >= 0) summary.add("training_seed", config.training_seed);
  if (!config.video.empty()) summary.add("video", config.video);
  if (group) summary.add("ranks", group->world_size());
  if (lead) core::atomic_write_text(out_dir + "/summary.json", summary.str() + "\n");
  if (lead && config.tensorboard) write_tensorboard(result, source, out_dir);
  return row;
}

}  // namespace cec::eval
