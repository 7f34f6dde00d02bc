#pragma once

// Errors of the router: sockets that cannot be opened or bound, and API misuse. Bad frames and bad datagrams
// are never exceptions - they are counted in the endpoint's statistics.

#include <stdexcept>
#include <string>

namespace vdt::mavlink_router {

class RouterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failed socket call: names the operation, the address and the errno text.
class SocketError : public RouterError {
 public:
  SocketError(const std::string& operation, const std::string& address, int error_number);
  [[nodiscard]] int error_number() const noexcept { return errno_; }

 private:
  int errno_;
};

}  // namespace vdt::mavlink_router
