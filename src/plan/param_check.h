#pragma once
// Boundary checks of the planners' parameter structs (private to src/plan/). Each throws
// std::invalid_argument with a message that names the field, what was expected and what was got,
// e.g. "GaitParams.duty_factor: expected a finite value in (0, 1), got 1.2".
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace quadarm::plan::detail {

[[noreturn]] inline void failParam(const std::string& field, const std::string& expected,
                                   double actual) {
  std::ostringstream msg;
  msg.precision(17);
  msg << field << ": expected " << expected << ", got " << actual;
  throw std::invalid_argument(msg.str());
}

inline void requirePositive(const std::string& field, double value) {
  if (!std::isfinite(value) || value <= 0.0) failParam(field, "a finite value > 0", value);
}

inline void requireNonNegative(const std::string& field, double value) {
  if (!std::isfinite(value) || value < 0.0) failParam(field, "a finite value >= 0", value);
}

inline void requireFinite(const std::string& field, double value) {
  if (!std::isfinite(value)) failParam(field, "a finite value", value);
}

// lo < value < hi
inline void requireOpenInterval(const std::string& field, double value, double lo, double hi) {
  if (!std::isfinite(value) || value <= lo || value >= hi) {
    std::ostringstream range;
    range << "a finite value in (" << lo << ", " << hi << ")";
    failParam(field, range.str(), value);
  }
}

// lo <= value < hi
inline void requireHalfOpenInterval(const std::string& field, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value >= hi) {
    std::ostringstream range;
    range << "a finite value in [" << lo << ", " << hi << ")";
    failParam(field, range.str(), value);
  }
}

}  // namespace quadarm::plan::detail
