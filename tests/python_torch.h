// The Python interpreter that can import Debian's python3-torch, for the optional cross-checks of
// exported policies (skipped with a message where it is absent).
#pragma once
#include <cstdlib>
#include <string>

namespace cec::test {

// "" when none can. Debian's python3-torch lives in the system interpreter, which a pyenv python3
// on PATH hides, so /usr/bin/python3 is tried first.
inline std::string python_with_torch() {
  for (const char* candidate : {"/usr/bin/python3", "python3"})
    if (std::system((std::string(candidate) + " -c 'import torch' > /dev/null 2>&1").c_str()) == 0) return candidate;
  return "";
}

}  // namespace cec::test
