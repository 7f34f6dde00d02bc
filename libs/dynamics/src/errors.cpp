#include "vdt/dynamics/errors.hpp"

#include <sstream>

namespace vdt::dynamics {

std::string describe_invalid(const std::string& where, const std::string& what, double value,
                             const std::string& reason) {
  std::ostringstream out;
  out.precision(17);
  out << where << ": " << what << " = " << value << ": " << reason;
  return out.str();
}

}  // namespace vdt::dynamics
