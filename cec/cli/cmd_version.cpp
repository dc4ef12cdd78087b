// `cec version`: the framework version and the LibTorch and thread configuration it runs with.
#include <ATen/Version.h>
#include <torch/torch.h>

#include <cstdio>
#include <cstdlib>

#include "cec/cli/command.h"
#include "cec/core/runtime.h"
#include "cec/core/version.h"

CEC_COMMAND("version", "print the version and the runtime configuration", "cec version",
            [](const std::vector<std::string>&) {
              std::printf("cec %s (LibTorch %s, %d intra-op threads)\n", cec::core::version(), TORCH_VERSION,
                          torch::get_num_threads());
              // The variables cec's re-exec fixes (cec/core/runtime.h), as this process sees them.
              std::printf("runtime:");
              for (const char* v : {"OMP_WAIT_POLICY", "OPENBLAS_CORETYPE", "ATEN_CPU_CAPABILITY", "ONEDNN_MAX_CPU_ISA"}) {
                const char* value = std::getenv(v);
                std::printf(" %s=%s", v, value ? value : "(unset)");
              }
              std::printf("\n");
              // ATen's kernel choice as LibTorch reports it ("CPU capability usage: AVX2").
              const std::string config = at::show_config();
              const std::string tag = "CPU capability usage: ";
              const size_t pos = config.find(tag);
              if (pos != std::string::npos)
                std::printf("ATen CPU kernels: %s\n", config.substr(pos + tag.size(), config.find('\n', pos) - pos - tag.size()).c_str());
              // oneDNN's (LibTorch's convolutions), as oneDNN reports it ("cpu_isa_avx2").
              const std::string isa = cec::core::onednn_cpu_isa();
              if (!isa.empty()) std::printf("oneDNN CPU ISA: %s\n", isa.c_str());
              return 0;
            });
