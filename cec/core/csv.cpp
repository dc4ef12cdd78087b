// The CSV number format.
#include "cec/core/csv.h"

#include <cmath>
#include <cstdio>

namespace cec::core {

std::string csv_number(double value) {
  if (std::isnan(value)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", value);
  return buf;
}

}  // namespace cec::core
