// The framework's version: CMakeLists.txt's project() VERSION, its one source (cmake/version.h.in).
#pragma once

namespace cec::core {

// "0.1.0"
const char* version();

}  // namespace cec::core
