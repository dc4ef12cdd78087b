// `cec dataset sequences CONFIG [key=value ...] [--count N] [--json]`: the curricular sequences a
// CEC training config's loader builds, as training draws them (cec/data/sequence_listing.h).
#include <cstdio>

#include "cec/cli/command.h"
#include "cec/config/train_config_file.h"
#include "cec/core/args.h"
#include "cec/core/error.h"
#include "cec/data/sequence_listing.h"

CEC_COMMAND("dataset sequences", "the curricular sequences a training config's loader builds",
            "cec dataset sequences CONFIG [key.sub=value ...] [--count N] [--json]\n"
            "  CONFIG     a `cec train` config of method cec (its data: curriculum and loader, with\n"
            "             data_file and overrides applied exactly as `cec train` reads them)\n"
            "  --count N  the first N sequences (default 5): sequence k is row k % batch_size of\n"
            "             batch k / batch_size of the training stream (loader.seed), after the\n"
            "             validation hold-out (loader.holdout) if any\n"
            "  --json     one JSON object per sequence with an `episodes` list of objects (level,\n"
            "             level_name, source, index, name, stage, difficulty, success, length)\n"
            "Text: one line per sequence (its file once when it has one), each episode as L<level> [<file>]#<index>\n"
            "stage <s> d <difficulty> "
            "success <0|1> len <steps>. No episode is read, only the files' metadata.\n",
            [](const std::vector<std::string>& argv) {
              const cec::core::Args args(argv, {"--json"});
              args.allow_only({"--count", "--json"});
              const std::string file = args.positional(0, "CONFIG (a cec train config)");
              const std::string method = cec::config::train_method(file, args.overrides());
              if (method != cec::train::kCecMethod)
                cec::fail_input(file, "method",
                                "cec (curricular sequences are CEC's; the baselines load every episode of the "
                                "curriculum as trajectories)",
                                "'" + method + "'");
              const int64_t count = args.get_int("--count", 5);
              if (count < 1) cec::fail_input("command line", "--count", "a positive number of sequences", std::to_string(count));
              cec::train::TrainConfig config = cec::config::load_train_config(file, args.overrides());
              config.data.loader.threads = 0;  // plans only: no worker threads
              const auto loaders = cec::data::make_loaders(config.data, file);
              const auto sequences = cec::data::list_sequences(*loaders.train, count);
              const std::string out = args.has("--json") ? cec::data::sequences_json_lines(sequences)
                                                         : cec::data::sequences_text(sequences);
              std::fwrite(out.data(), 1, out.size(), stdout);
              return 0;
            });
