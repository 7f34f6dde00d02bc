#pragma once
// Private helpers that turn a violated parameter constraint into a ParameterError naming the parameter.

#include <cmath>
#include <string>

#include "vdt/propulsion/errors.hpp"

namespace vdt::propulsion::detail {

inline void requireFinite(const std::string& name, double v) {
  if (!std::isfinite(v)) throw ParameterError(name, v, "must be finite");
}
inline void requirePositive(const std::string& name, double v) {
  requireFinite(name, v);
  if (!(v > 0.0)) throw ParameterError(name, v, "must be > 0");
}
inline void requireNonNegative(const std::string& name, double v) {
  requireFinite(name, v);
  if (v < 0.0) throw ParameterError(name, v, "must be >= 0");
}
inline void requireInRange(const std::string& name, double v, double lo, double hi, const char* why) {
  requireFinite(name, v);
  if (v < lo || v > hi) throw ParameterError(name, v, why);
}
inline std::string indexed(const std::string& name, std::size_t i) {
  return name + "[" + std::to_string(i) + "]";
}

}  // namespace vdt::propulsion::detail
