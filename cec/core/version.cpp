// The version string, from the header CMake generates out of project() VERSION.
#include "cec/core/version.h"

#include "cec_version.h"

namespace cec::core {

const char* version() { return CEC_VERSION; }

}  // namespace cec::core
