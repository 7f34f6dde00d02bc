#pragma once

#include <stdexcept>
#include <string>

namespace vdt::dynamics {

// A parameter, option or input that the dynamics library cannot accept. The message names the
// owning component, the parameter, its value and the reason.
class InvalidParameter : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A numerical integrator that could not continue (CVODE error flag, non-finite state, ...).
class IntegratorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Builds the "<where>: <what> = <value>: <reason>" message every check in this library uses.
std::string describe_invalid(const std::string& where, const std::string& what, double value,
                             const std::string& reason);

// Throws InvalidParameter unless `ok`; the message is built only on failure.
inline void require(bool ok, const char* where, const char* what, double value, const char* reason) {
  if (!ok) throw InvalidParameter(describe_invalid(where, what, value, reason));
}

}  // namespace vdt::dynamics
