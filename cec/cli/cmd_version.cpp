// `cec version`: the framework version and the LibTorch and thread configuration it runs with.
#include <torch/torch.h>

#include <cstdio>

#include "cec/cli/command.h"
#include "cec/core/version.h"

CEC_COMMAND("version", "print the version and the runtime configuration", "cec version",
            [](const std::vector<std::string>&) {
              std::printf("cec %s (LibTorch %s, %d intra-op threads)\n", cec::core::version(), TORCH_VERSION,
                          torch::get_num_threads());
              return 0;
            });
