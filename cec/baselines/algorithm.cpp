// Shared pieces of the baselines' interface.
#include "cec/baselines/algorithm.h"

#include <ATen/CPUGeneratorImpl.h>

namespace cec::baselines {

at::Generator torch_generator(core::Rng& rng) { return at::make_generator<at::CPUGeneratorImpl>(rng.next_u64()); }

}  // namespace cec::baselines
