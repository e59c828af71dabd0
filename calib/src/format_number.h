#pragma once
// Fixed-point number text for calib's summaries and reports (internal to calib/src).
#include <iomanip>
#include <sstream>
#include <string>

namespace facecap::calib::detail {

inline std::string fmt(double v, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

}  // namespace facecap::calib::detail
