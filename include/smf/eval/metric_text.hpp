#pragma once
// A metric as report text: printf-formatted, non-finite values written as nan / inf (a diverged
// model must show in a table, not vanish), very large values in %.3g.
#include <cmath>
#include <cstdio>
#include <string>

namespace smf {

inline std::string metric_text(double v, const char* format = "%.2f") {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 1e6 ? "%.3g" : format, v);
  return buf;
}

}  // namespace smf
