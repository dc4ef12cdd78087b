// `cec checkpoint loss RUN [--data FILE] [--batches N] [--checkpoint STEP]`: the imitation loss
// (masked NLL per valid step, as the trainer's validation computes it) of a CEC run's checkpoints
// on its own data or on other data, e.g. the demonstrations a dataset's `valid` masks held out.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cec/cli/command.h"
#include "cec/config/train_config_file.h"
#include "cec/core/yaml_bind.h"
#include "cec/core/error.h"
#include "cec/core/json.h"
#include "cec/train/batch_loss.h"
#include "cec/train/checkpoint.h"

namespace {

const char* kLossHelp =
    "cec checkpoint loss RUN [--data FILE] [--batches N] [--checkpoint STEP]\n"
    "  RUN             a CEC run folder (config.yaml and checkpoints/ as `cec train` writes them)\n"
    "  --data FILE     a YAML file of data options (curriculum:, loader:, as a curriculum preset in\n"
    "                  scripts/configs/curricula/) applied over the run's data section: keys it sets\n"
    "                  replace the run's (a list, such as curriculum.levels, whole); a relative\n"
    "                  curriculum.data_dir is taken from FILE's folder. Default: the run's own data.\n"
    "  --batches N     batches 0 .. N-1 of the loader (each the same for the same index; default 8);\n"
    "                  with loader.holdout > 0 the held-out episodes, as the trainer's validation\n"
    "                  (its val_loss at validate_batches), else all of the data's episodes\n"
    "  --checkpoint S  only checkpoints/step_<S>.pt (default: every checkpoint of the run)\n"
    "Prints one JSON line per checkpoint: the mean NLL per valid step over the batches (the\n"
    "trainer's validation loss: no augmentation, eval mode, the run's cross_episodic setting), the\n"
    "valid steps it covers, and the mean NLL by episode index of a sequence (0 = a sequence's first\n"
    "episode). Baseline runs are refused (their losses are not this one).";

std::string list_json(const std::vector<double>& v) {
  std::ostringstream o;
  o << '[';
  for (size_t i = 0; i < v.size(); ++i) o << (i ? ", " : "") << cec::core::json_number(v[i]);
  o << ']';
  return o.str();
}

int run_loss(const std::vector<std::string>& argv) {
  const cec::core::Args args(argv);
  args.allow_only({"--data", "--batches", "--checkpoint"});
  if (!args.overrides().empty())
    cec::fail_input("command line", "'" + args.overrides()[0] + "'", "no key=value overrides (data: --data FILE)",
                    "an override");
  if (args.positionals().size() != 1)
    cec::fail_input("command line", "RUN", "one CEC run folder", std::to_string(args.positionals().size()) + " paths");
  const std::string run = args.positionals()[0];
  const std::string config_file = run + "/config.yaml";
  if (!std::filesystem::is_regular_file(config_file))
    cec::fail_input(run, "config.yaml", "a run folder written by `cec train`", "no config.yaml");
  const std::string method = cec::config::train_method(config_file, {});
  if (method != cec::train::kCecMethod)
    cec::fail_input(config_file, "method", "cec (the loss of a baseline run is its own method's)", "'" + method + "'");
  cec::train::TrainConfig config = cec::config::load_train_config(config_file, {});
  if (config.source != cec::train::DataSource::kLoader)
    cec::fail_input(config_file, "source", "loader (a run trained on recorded episodes)",
                    std::string("'") + cec::core::enum_name(config.source) + "'");
  if (args.has("--data")) {
    const std::string file = args.get("--data", "");
    const YAML::Node node = cec::config::load_with_overrides(file, {}, {"curriculum.data_dir"});
    if (!node.IsMap() || !(node["curriculum"] || node["loader"]))
      cec::fail_input(file, "curriculum", "data options (curriculum: and/or loader:)", "neither key");
    cec::config::from_yaml(node, config.data, "", file);
  }
  const int64_t batches = args.get_int("--batches", 8);
  if (batches < 1) cec::fail_input("command line", "--batches", "a count >= 1", std::to_string(batches));

  const std::string ckpt_dir = run + "/checkpoints";
  auto checkpoints = cec::train::list_checkpoints(ckpt_dir);
  if (args.has("--checkpoint")) {
    const int64_t step = args.get_int("--checkpoint", 0);
    checkpoints.erase(std::remove_if(checkpoints.begin(), checkpoints.end(), [&](const auto& c) { return c.first != step; }),
                      checkpoints.end());
    if (checkpoints.empty())
      cec::fail_input(ckpt_dir, "step_" + std::to_string(step) + ".pt", "a checkpoint of the run", "no such file");
  }
  if (checkpoints.empty()) cec::fail_input(ckpt_dir, "", "at least one checkpoint", "none");

  // The held-out episodes when the data holds some out (the trainer's validation loader: the
  // run's val_loss is this loss at validate_batches batches), else all of them; no worker threads,
  // so batch i is a function of i alone.
  config.data.loader.threads = 0;
  const std::string where = args.has("--data") ? args.get("--data", "") : config_file;
  auto loaders = cec::data::make_loaders(config.data, where);
  auto& loader = loaders.validation ? loaders.validation : loaders.train;
  std::vector<cec::data::Batch> data;
  for (int64_t i = 0; i < batches; ++i) data.push_back(loader->make_batch(i));

  cec::models::CecPolicy policy(config.policy);  // the weights come from each checkpoint
  for (const auto& [step, path] : checkpoints) {
    cec::train::load_model_weights(path, *policy);
    const auto v = cec::train::held_out_loss(*policy, batches, [&](int64_t i) { return data[static_cast<size_t>(i)]; },
                                             config.train.cross_episodic, torch::kCPU);
    std::vector<double> per_episode;
    for (size_t e = 0; e < v.by_episode.nll.size(); ++e) per_episode.push_back(v.by_episode.mean(e));
    std::printf("%s\n", cec::core::JsonLine()
                            .add("run", run)
                            .add("checkpoint", path)
                            .add("step", step)
                            .add("data", where)
                            .add("held_out", loaders.validation != nullptr)
                            .add("cross_episodic", config.train.cross_episodic)
                            .add("batches", batches)
                            .add("valid_steps", v.valid_steps)
                            .add("nll", v.nll)
                            .add_raw("nll_by_episode", list_json(per_episode))
                            .str()
                            .c_str());
  }
  return 0;
}

}  // namespace

CEC_COMMAND("checkpoint loss", "imitation loss of a CEC run's checkpoints on its data or other data (JSON lines)",
            kLossHelp, run_loss);
